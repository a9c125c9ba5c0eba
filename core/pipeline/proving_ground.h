#pragma once
// The proving ground's judgement of a run (`robustness`): a simulated survey run end to end
// and measured against its truth (per-session clock-offset error, ATE against the raw odometry
// and the RTK-only georeference, AWD against the floor, connectivity of truly overlapping
// pairs, the flags raised and whether the unheld-stretch check predicted its error), the
// worst / p95 / median over many surveys, and the injected-fault table (one session's clock
// offset or RTK made wrong on purpose). The CLI draws the surveys and prints the rows.
#include <nlohmann/json.hpp>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "io/session.h"

namespace umf::pipeline {

/// The run of `sessions` (with ground_truth/ in their folders) judged against the truth; a
/// JSON row (docs/benchmarks.md explains its fields), or {"error": …} when it cannot run.
/// `relief_m`: the terrain's relief, kept in the row for the connectivity split.
nlohmann::json evaluateSurvey(const std::vector<io::Session>& sessions, double relief_m,
                              ProgressSink& progress = nullProgress());

/// Worst / p95 / median of each metric over `surveys` (rows of evaluateSurvey) and the counts
/// the targets are stated in (rows with an error are left out).
nlohmann::json summariseSurveys(const nlohmann::json& surveys);

/// Session `faulty` of `sessions` given a wrong clock offset (0.5, 1, 3, 10 s) or a constant
/// RTK bias (1, 5, 20 m), each run to the coarse stage on the clean scene graph: per case the
/// faulty session's ATE and RTK status, every session's ATE against the clean run, the worst
/// ratio among the others and the flags. The clean case is the first row.
Expected<nlohmann::json> injectedFaultTable(const std::vector<io::Session>& sessions, int faulty);

}  // namespace umf::pipeline
