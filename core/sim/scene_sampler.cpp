#include "sim/scene_sampler.h"

#include <cmath>
#include <random>

namespace umf::sim {

PointCloud sampleScene(const Scene& scene, const SamplerConfig& config, ProgressSink& progress) {
  const double h = config.half_extent_m > 0 ? config.half_extent_m : scene.config().half_extent_m;
  const int n = std::max(1, int(std::floor(2 * h / config.spacing_m)));
  const double z = scene.maxGround() + config.altitude_m;
  const double tilt = config.max_tilt_deg * M_PI / 180.0;
  std::mt19937 rng(config.seed);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5), angle(0, 2 * M_PI), unit(0, 1);
  PointCloud cloud;
  cloud.reserve(size_t(n) * n);
  for (int j = 0; j < n; ++j) {
    if (progress.cancelled()) break;
    progress.report(double(j) / n, "sampling scene");
    for (int i = 0; i < n; ++i) {
      const double x = -h + (i + 0.5 + jitter(rng)) * config.spacing_m;
      const double y = -h + (j + 0.5 + jitter(rng)) * config.spacing_m;
      const double off = tilt * std::sqrt(unit(rng)), az = angle(rng);
      const Eigen::Vector3d d(std::sin(off) * std::cos(az), std::sin(off) * std::sin(az),
                              -std::cos(off));
      // Aim the tilted ray at the grid point on the ground, so coverage stays uniform.
      const double ground = scene.groundHeight(x, y);
      const double t = (z - ground) / std::cos(off);
      const Eigen::Vector3d origin = Eigen::Vector3d(x, y, ground) - t * d;
      if (auto hit = scene.castRay(origin, d, t + 50.0, rng)) {
        cloud.points.push_back(hit->point.cast<float>());
        cloud.intensity.push_back(hit->intensity);
        cloud.rgb.push_back(hit->rgb);
      }
    }
  }
  progress.report(1.0, "sampling scene");
  return cloud;
}

}  // namespace umf::sim

#include "sim/presets.h"

namespace umf::sim {

PointCloud demoCloud(size_t approx_points, ProgressSink& progress) {
  const Preset demo = *preset("demo");
  const Scene scene = Scene::generate(demo.scene);
  SamplerConfig sampler;
  sampler.spacing_m =
      2.0 * demo.scene.half_extent_m / std::sqrt(double(std::max<size_t>(approx_points, 100)));
  return sampleScene(scene, sampler, progress);
}

}  // namespace umf::sim
