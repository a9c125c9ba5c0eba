#pragma once
// Surveys drawn at random for the robustness proving ground: each unlike the presets in several
// ways at once (take-off style, RTK log start, rate and latency jitter, clock offset anywhere in
// ±30 s plus leap seconds, fix episodes and dropouts, terrain relief, drift, scan rate, point
// density, 2–6 sessions). Reproducible: the same seed and index give the same survey.
#include <cstdint>
#include <string>

#include "sim/presets.h"

namespace umf::sim {

struct RandomSurvey {
  Preset preset;            ///< name "random-<seed>-<index>"
  int sessions = 4;         ///< flights of the survey
  std::string description;  ///< one line: what was drawn
};

RandomSurvey drawRandomSurvey(uint32_t seed, int index);

}  // namespace umf::sim
