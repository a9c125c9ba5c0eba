#include "sim/livox.h"

#include <cmath>

namespace umf::sim {

Eigen::Vector3d livoxDirection(const LivoxConfig& config, double t, int channel) {
  // Each channel is the same rosette shifted in phase; u, v lie in the unit disc.
  const double phase = 2.0 * M_PI * channel / std::max(1, config.channels);
  const double a = 2.0 * M_PI * config.prism_a_hz * t + phase;
  const double b = 2.0 * M_PI * config.prism_b_hz * t - 0.5 * phase;
  const double u = 0.5 * (std::cos(a) + std::cos(b));
  const double v = 0.5 * (std::sin(a) + std::sin(b));
  const double half_h = 0.5 * config.fov_horizontal_deg * M_PI / 180.0;
  const double half_v = 0.5 * config.fov_vertical_deg * M_PI / 180.0;
  return Eigen::Vector3d(1.0, std::tan(u * half_h), std::tan(v * half_v)).normalized();
}

}  // namespace umf::sim
