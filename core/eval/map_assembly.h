#pragma once
// Maps for evaluation: every session's scans (thinned) kept in memory once, then placed with
// any set of poses and voxel-thinned, so that several pose sets (the ablation's columns) are
// compared on the same points.
#include <Eigen/Geometry>
#include <vector>

#include "common/error.h"
#include "common/pose.h"
#include "common/progress.h"
#include "io/session.h"

namespace umf::eval {

struct ScanCache {
  std::vector<std::vector<size_t>> scan_index;                    ///< per session: pose index
  std::vector<std::vector<std::vector<Eigen::Vector3f>>> points;  ///< per session, per kept scan
};

/// Every `scan_stride`-th scan of each session, body frame, returns under `min_range_m` dropped.
Expected<ScanCache> loadScanCache(const std::vector<io::Session>& sessions, int scan_stride,
                                  double min_range_m = 1.0,
                                  ProgressSink& progress = nullProgress());

/// The cached scans placed with `poses` (per session, world frame W), mapped by T_out_world and
/// thinned to one centroid per `voxel_m` voxel.
std::vector<Eigen::Vector3f> assembleMap(const ScanCache& cache,
                                         const std::vector<Trajectory>& poses,
                                         const Eigen::Isometry3d& T_out_world, double voxel_m);

}  // namespace umf::eval
