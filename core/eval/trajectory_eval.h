#pragma once
// Trajectory accuracy against the truth (same timestamps, same frame): ATE as the RMSE of
// positions, absolute and after the best rigid (SE(3)) alignment, and the RPE per 100 m: the
// translation error of the relative pose between scans 100 m of path apart, as % of 100 m.
#include <vector>

#include "common/pose.h"
#include "io/geo.h"

namespace umf::eval {

struct TrajectoryError {
  double ate_m = 0.0, ate_aligned_m = 0.0, ate_max_m = 0.0;
  double rpe_percent = 0.0;  ///< mean translation error per 100 m, %
  size_t poses = 0;
};

/// All sessions together (one alignment for all in the aligned ATE).
TrajectoryError trajectoryError(const std::vector<Trajectory>& estimate,
                                const std::vector<Trajectory>& truth, double segment_m = 100.0);

/// The rigid transform between two local ENU frames (exact at the origins, good to well
/// under a millimetre over a few kilometres).
Eigen::Isometry3d enuToEnu(const io::EnuFrame& from, const io::EnuFrame& to);

}  // namespace umf::eval
