#pragma once
// Dense, noise-free sampling of a scene from above: the reference map of ground truth and the
// GUI's built-in demo cloud. Rays start on a regular grid at a fixed altitude and look down
// with a small random tilt, so walls and trunks get returns too.
#include "common/point_cloud.h"
#include "common/progress.h"
#include "sim/scene.h"

namespace umf::sim {

struct SamplerConfig {
  double spacing_m = 0.5;       ///< grid spacing of the ray origins
  double altitude_m = 150.0;    ///< origin height above the highest ground
  double max_tilt_deg = 25.0;   ///< random tilt of each ray off nadir
  double half_extent_m = -1.0;  ///< sampled area [-h, h]²; < 0: the whole scene
  uint32_t seed = 7;
};

PointCloud sampleScene(const Scene& scene, const SamplerConfig& config,
                       ProgressSink& progress = nullProgress());

}  // namespace umf::sim

namespace umf::sim {
/// The GUI's demo cloud: the `demo` preset's scene sampled to about `approx_points` points.
PointCloud demoCloud(size_t approx_points, ProgressSink& progress = nullProgress());
}  // namespace umf::sim
