#pragma once
// Versions of the libraries the engine is built against, for the About dialog and --version.
#include <string>
#include <utility>
#include <vector>

namespace umf {

/// Project version ("0.1.0").
std::string projectVersion();

/// (library, version) pairs for Eigen, PCL, Ceres, GeographicLib, OpenCV, TBB, nlohmann-json.
std::vector<std::pair<std::string, std::string>> coreLibraryVersions();

}  // namespace umf
