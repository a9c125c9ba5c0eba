#pragma once
// Closed-form rigid alignment of corresponding points (Umeyama 1991 without scale), and the
// yaw-only variant for gravity-aligned frames when the points are nearly collinear (a straight
// start-up flight leaves the roll about its line unobservable).
#include <Eigen/Geometry>
#include <vector>

namespace umf {

enum class AlignMode { Full, YawOnly, Auto };

struct RigidAlignment {
  Eigen::Isometry3d T_dst_src = Eigen::Isometry3d::Identity();
  bool yaw_only = false;
  double rmse_m = 0.0, max_m = 0.0;
  std::vector<double> residuals_m;
  bool ok = false;
};

/// Auto uses the full SVD unless the source points' second principal spread is under 2 % of
/// the first (collinear), then yaw only.
RigidAlignment rigidAlign(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& dst,
                          AlignMode mode = AlignMode::Auto);

/// RMSE of the best similarity fit (Umeyama with scale, the scale held within 5 % of 1):
/// insensitive to an odometry scale error, used to compare candidate time offsets.
double similarityResidual(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& dst);
/// Each pair's residual after that similarity fit (empty for fewer than 3 pairs).
std::vector<double> similarityResiduals(const std::vector<Eigen::Vector3d>& src,
                                        const std::vector<Eigen::Vector3d>& dst);

}  // namespace umf
