#pragma once
// The map's own check where sessions overlap: a pair whose surfaces disagree by more than a
// threshold (95 % of the DSM height differences), and a pair that overlaps over a large area
// (in m², or as a share of the smaller session's covered area) without one accepted loop
// between them, become flags of the run.
#include <vector>

#include "eval/overlap_qa.h"
#include "io/session.h"
#include "pipeline/run.h"

namespace umf::pipeline {

struct OverlapCheckConfig {
  double max_dz_p95_m = 0.5;          ///< RunOptions::overlap_warning_m
  double min_area_m2 = 2000.0;        ///< smaller overlaps are not judged
  double unlinked_area_m2 = 10000.0;  ///< a pair this large with no loop is a warning …
  /// … and so is one that shares this much of the smaller session's covered area: two 90 s
  /// flights on the proving ground sharing 16 % of their DSM (5 800–7 700 m²) had no loop
  /// and no warning (random-2026-9, -12, -13 at f627f07).
  double unlinked_share = 0.15;
};

/// Flags (stage `stage`) for the pairs of `overlaps` (indices into the run's sessions).
std::vector<Flag> overlapFlags(const std::vector<io::Session>& sessions, const RunResult& result,
                               const std::vector<eval::PairOverlap>& overlaps,
                               const OverlapCheckConfig& config, Stage stage);

/// The overlap QA of the run's current poses on preview clouds (every 10th scan, 0.5 m voxels,
/// 2 m DSM cells, as the GUI's overlap panel).
std::vector<eval::PairOverlap> runOverlapQa(const std::vector<io::Session>& sessions,
                                            const RunResult& result);

}  // namespace umf::pipeline
