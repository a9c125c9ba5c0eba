#pragma once
// A session's ground_truth/ folder (simulator output; evaluation only, never the pipeline).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/pose.h"
#include "io/geo.h"
#include "io/session.h"

namespace umf::eval {

struct GroundTruth {
  double rtk_time_offset_s = 0.0;  ///< t_rtk + offset = t_odometry
  io::Geodetic enu_origin;         ///< frame of `poses` and the reference map
  Trajectory poses;                ///< true body poses, same timestamps as poses.txt
  std::string map_path;            ///< ground_truth/map.pcd, empty when absent
};

/// Reads `<session folder>/ground_truth/`; an error names the file when it is missing or bad.
Expected<GroundTruth> readGroundTruth(const std::string& session_folder);

/// Every session's truth in one project ENU frame: what the evaluation commands compare with.
struct SurveyTruth {
  std::vector<Trajectory> poses;           ///< per session, in the project ENU frame
  std::vector<Eigen::Vector3f> reference;  ///< the first session's reference map, same frame
};

/// Fails when a session has no ground_truth/, or none has a reference map and `need_map`.
Expected<SurveyTruth> readSurveyTruth(const std::vector<io::Session>& sessions,
                                      const io::EnuFrame& project, bool need_map = true);

}  // namespace umf::eval
