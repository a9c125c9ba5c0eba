#pragma once
// A session's ground_truth/ folder (simulator output; evaluation only, never the pipeline).
#include <string>

#include "common/error.h"
#include "common/pose.h"
#include "io/geo.h"

namespace umf::eval {

struct GroundTruth {
  double rtk_time_offset_s = 0.0;  ///< t_rtk + offset = t_odometry
  io::Geodetic enu_origin;         ///< frame of `poses` and the reference map
  Trajectory poses;                ///< true body poses, same timestamps as poses.txt
  std::string map_path;            ///< ground_truth/map.pcd, empty when absent
};

/// Reads `<session folder>/ground_truth/`; an error names the file when it is missing or bad.
Expected<GroundTruth> readGroundTruth(const std::string& session_folder);

}  // namespace umf::eval
