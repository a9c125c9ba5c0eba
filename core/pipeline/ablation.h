#pragma once
// The paper's ablation on one survey with its truth: the raw rigid placement, the root frame,
// coarse without and with the spatiotemporal alignment, coarse + fine, LiDAR-only, RTK-only and
// the true poses, each judged by AWD / SCS (against the reference map), ATE and RPE, with the
// time it took; plus named parameter variants of the full method on the same scene graph.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/pose.h"
#include "common/progress.h"
#include "eval/ground_truth.h"
#include "eval/map_assembly.h"
#include "io/session.h"
#include "pipeline/run.h"

namespace umf::pipeline {

/// The full method with other parameters ("name:group.k=v,…" on the command line).
struct AblationVariant {
  std::string name;
  RunOptions options;
};

/// {"columns": [...]} (and "error" or "variant_errors" when a run failed). The RTK clock of
/// the run without time alignment is shifted by `nominal_clock_offset_s` (the whole leap
/// seconds a user would correct by hand).
nlohmann::json ablationColumns(const std::vector<io::Session>& sessions,
                               double nominal_clock_offset_s, const RunOptions& base,
                               const std::vector<AblationVariant>& variants,
                               ProgressSink& progress = nullProgress());

/// One column: `poses` (project ENU) judged against the truth; `seconds` as given.
nlohmann::json mapColumn(const std::string& name, const std::vector<Trajectory>& poses,
                         const eval::SurveyTruth& truth, const eval::ScanCache& cache,
                         double seconds);

}  // namespace umf::pipeline
