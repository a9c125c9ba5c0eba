#pragma once
// Loops against the simulator's truth. A loop is true when its T_a_b is within 2 m and 5° of
// the true relative pose of its two keyframes; the positives are the keyframe pairs whose
// true submaps overlap by at least 30 % (shared occupied 2 m voxels over the smaller submap).
#include <Eigen/Geometry>
#include <vector>

#include "common/pose.h"
#include "graph/keyframes.h"
#include "graph/loops.h"

namespace umf::eval {

struct LoopTruthConfig {
  double max_translation_m = 2.0, max_rotation_deg = 5.0;
  double overlap_min = 0.3, overlap_voxel_m = 2.0;
  double skip_intra_s = 30.0;  ///< same-session pairs closer in time are not loops
};

struct LoopTruth {
  std::vector<bool> loop_true;  ///< per loop
  std::vector<double> translation_error_m, rotation_error_deg;
  /// The error as a right-perturbation twist [translation; rotation vector] of the loop's
  /// T_a_b: T_a_b = T_true · exp(error), the convention of the loop's information matrix.
  std::vector<Eigen::Matrix<double, 6, 1>> error_twist;
  size_t positives = 0;        ///< keyframe pairs that truly overlap
  size_t positives_found = 0;  ///< … with an accepted true loop
  size_t inter_positives = 0, inter_found = 0;
  /// Keyframes with at least one positive partner, and those with an accepted true loop.
  size_t queries_with_positive = 0, queries_found = 0;
  /// Session pairs (indices) whose keyframes truly overlap somewhere.
  std::vector<std::pair<int, int>> overlapping_session_pairs;
};

/// `truth[s]` is session s's true trajectory (any fixed world frame), same timestamps as its
/// odometry poses.
LoopTruth evaluateLoops(const graph::KeyframeSet& keyframes, const std::vector<graph::Loop>& loops,
                        const std::vector<Trajectory>& truth, const LoopTruthConfig& config = {});

struct LoopScore {
  size_t total = 0, true_loops = 0;
  double precision() const { return total ? double(true_loops) / double(total) : 1.0; }
};
/// Precision of the loops selected by `pred` (e.g. verified, accepted).
template <class Pred>
LoopScore scoreLoops(const std::vector<graph::Loop>& loops, const LoopTruth& truth, Pred pred) {
  LoopScore s;
  for (size_t i = 0; i < loops.size(); ++i)
    if (pred(loops[i])) ++s.total, s.true_loops += truth.loop_true[i];
  return s;
}

/// Inter-session ATE: the root session's estimate aligned rigidly to its truth, the same
/// transform applied to every other session, RMSE of the other sessions' positions (m). It
/// holds each session's drift as well as the error of its placement relative to the root.
double interSessionAte(const std::vector<Trajectory>& estimate,
                       const std::vector<Trajectory>& truth, size_t root);

/// The sessions' mutual offset where they meet, without the drift elsewhere: at every
/// accepted true inter-session loop, how far the estimate's relative position of the two
/// keyframes is from the true one (median, m; 0 without such loops).
double offsetWhereSessionsMeet(const std::vector<Trajectory>& estimate,
                               const std::vector<Trajectory>& truth, size_t root,
                               const graph::KeyframeSet& keyframes,
                               const std::vector<graph::Loop>& loops, const LoopTruth& truth_loops);

}  // namespace umf::eval
