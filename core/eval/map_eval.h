#pragma once
// MapEval's metrics as the paper's equations define them (Hu et al., MapEval 2025):
// - both maps are cut into `voxel_m` voxels; a voxel is compared when both maps have at least
//   `min_points` points in it (voxels present in one map only are ignored, as in MapEval);
// - each voxel's points give a Gaussian N(μ, Σ) per map (covariance divided by n − 1 once);
// - W2² = |μ1 − μ2|² + tr(Σ1 + Σ2 − 2 (Σ2^½ Σ1 Σ2^½)^½) with true symmetric matrix square
//   roots. (The public MapEval code divides the covariances by n − 1 three times and uses
//   Cholesky factors for the cross term, so its AWD is close to the mean centroid distance.)
// - AWD = mean of W2 over compared voxels;
// - SCS = mean over compared voxels of std/mean of W2 over the compared voxels within
//   ±`neighbourhood` voxels (cube, centre excluded; 1 330 neighbours at 5, as MapEval).
//
// Our default `min_points` is 50, not MapEval's 100: the simulator's maps are thinned to
// 0.2 m, where a flat 3 m voxel holds at most 225 points and a wall much fewer.
#include <Eigen/Core>
#include <vector>

namespace umf::eval {

struct MapEvalConfig {
  double voxel_m = 3.0;
  int min_points = 50;
  int neighbourhood = 5;
};

struct MapEvalResult {
  double awd_m = 0.0, scs = 0.0;
  size_t voxels_compared = 0;
};

MapEvalResult evaluateMap(const std::vector<Eigen::Vector3f>& estimate,
                          const std::vector<Eigen::Vector3f>& reference,
                          const MapEvalConfig& config = {});

/// 2-Wasserstein distance between two Gaussians.
double wasserstein2(const Eigen::Vector3d& mu1, const Eigen::Matrix3d& sigma1,
                    const Eigen::Vector3d& mu2, const Eigen::Matrix3d& sigma2);

}  // namespace umf::eval
