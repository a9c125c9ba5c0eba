#pragma once
// RTK from a ROS1 bag (format 2.0), read without ROS: chunks uncompressed, bz2 or lz4;
// sensor_msgs/NavSatFix messages, and DJI's std_msgs/UInt8 `rtk_info_position` solution type
// (50 fixed, 16 single, 17–48 float) when the bag has it. DJI's NavSatFix carries no
// covariance: sigma then comes from the fix-type table.
#include <string>

#include "common/error.h"
#include "io/rtk.h"

namespace umf::io {

struct RosbagRtkOptions {
  std::string fix_topic;          ///< NavSatFix topic; empty: the one named *rtk*, else the first
  std::string solution_topic;     ///< UInt8 solution-type topic; empty: *rtk_info_position* if any
  bool altitude_is_msl = false;   ///< DJI publishes height above mean sea level
  double geoid_separation_m = 0;  ///< added to MSL heights to make them ellipsoidal
  RtkSigmaTable sigma_table;
};

struct RosbagRtk {
  RtkReadResult rtk;
  std::string fix_topic, solution_topic;
  size_t chunks = 0, messages = 0;
};

Expected<RosbagRtk> readRosbagRtk(const std::string& path, const RosbagRtkOptions& options = {});

/// DJI rtk_info_position solution type to GGA-style fix quality.
FixType fixFromDjiSolution(int solution);

}  // namespace umf::io
