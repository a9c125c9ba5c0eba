#pragma once
// Checks input files before a job uses them: each path is read by the reader its kind needs
// (session folder with every scan, PCD, TUM poses, RTK CSV, NMEA, ROS bag, LAS, project file)
// and the result says what was found, what was dropped and what is wrong, naming the file,
// line, byte or key. The CLI's `check` command and the malformed-input tests use it.
#include <string>
#include <vector>

#include "common/error.h"

namespace umf::pipeline {

struct InputCheck {
  std::string path;
  std::string kind;     ///< "session", "pcd", "tum", "rtk-csv", "checkpoints", "nmea", "rosbag",
                        ///< "las", "project"
  std::string summary;  ///< what was read, e.g. "3 poses, 3 scans, 12 RTK fixes"
  std::vector<std::string> warnings;  ///< what was dropped or assumed
  bool ok = false;
  Error error;  ///< when !ok
};

/// The kind of input a path holds, from its extension or (for a folder) its layout; "" when
/// it cannot be told.
std::string inputKindOf(const std::string& path);

/// Reads the input at `path` with the reader of its kind. Never throws.
InputCheck checkInput(const std::string& path);

}  // namespace umf::pipeline
