#pragma once
// Named simulator presets: the paper's eight scene types, `small` (seconds, for unit tests)
// and `demo` (the README's built-in demo project).
#include <string>
#include <vector>

#include "common/error.h"
#include "sim/scene.h"

namespace umf::sim {

struct FlightConfig {
  int sessions = 4;           ///< partially overlapping flight sessions
  double altitude_m = 100.0;  ///< above the highest ground of the area
  double speed_mps = 10.0;
  double strip_spacing_m = 60.0;  ///< lawn-mower line spacing
  double block_m = 300.0;         ///< side of each session's square block
  double block_overlap = 0.35;    ///< overlap fraction between neighbouring blocks
  double hover_s = 3.0;           ///< hover before the start-up motion
  double max_duration_s = 600.0;  ///< a session's flight is cut at this duration
  double scan_rate_hz = 10.0;
  double points_per_second = 240000.0;  ///< Livox Avia: about 240 k points/s
  double rtk_rate_hz = 5.0;
};

struct Preset {
  std::string name;
  std::string character;  ///< one line on what makes this scene hard
  SceneConfig scene;
  FlightConfig flight;
};

/// Every preset name, in the order the ablation reports them.
std::vector<std::string> presetNames();
/// The eight scene presets of the paper (no `small`, `demo`).
std::vector<std::string> scenePresetNames();
Expected<Preset> preset(const std::string& name);

}  // namespace umf::sim
