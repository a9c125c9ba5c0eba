#pragma once
// Stamped rigid poses. Names follow T_target_source: T_world_body maps body-frame points into
// the world (odometry or ENU) frame.
#include <Eigen/Geometry>
#include <vector>

namespace umf {

struct StampedPose {
  double t_s = 0.0;  ///< timestamp on the clock of the trajectory it belongs to, seconds
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<StampedPose>;

/// Pose from translation and unit quaternion (Hamilton, as TUM files store it).
Eigen::Isometry3d makePose(const Eigen::Vector3d& t, const Eigen::Quaterniond& q);

/// Total path length of a trajectory, metres.
double pathLength(const Trajectory& trajectory);

}  // namespace umf
