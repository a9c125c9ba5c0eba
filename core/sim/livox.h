#pragma once
// Livox Avia-like scan pattern: a non-repetitive rosette from two counter-rotating prisms,
// 70.4° × 77.2° field of view, six laser channels, with 2 cm range noise.
#include <Eigen/Core>

namespace umf::sim {

struct LivoxConfig {
  double fov_horizontal_deg = 70.4;
  double fov_vertical_deg = 77.2;
  double prism_a_hz = 1103.7;  ///< the two prism frequencies; incommensurate, so the
  double prism_b_hz = -683.3;  ///< pattern never repeats and fills the FOV over time
  int channels = 6;
  double range_noise_m = 0.02;
  double max_range_m = 450.0;
};

/// Unit ray direction in the LiDAR frame (x = boresight) of the point fired at time t (s)
/// by `channel`.
Eigen::Vector3d livoxDirection(const LivoxConfig& config, double t, int channel);

}  // namespace umf::sim
