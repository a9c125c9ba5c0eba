#include "common/versions.h"

#include <GeographicLib/Config.h>
#include <ceres/version.h>
#include <oneapi/tbb/version.h>
#include <pcl/pcl_config.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core/version.hpp>

#ifndef UMF_VERSION
#define UMF_VERSION "0.0.0"
#endif

namespace umf {

std::string projectVersion() {
  return UMF_VERSION;
}

std::vector<std::pair<std::string, std::string>> coreLibraryVersions() {
  auto dotted = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  return {
      {"Eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"PCL", PCL_VERSION_PRETTY},
      {"Ceres", CERES_VERSION_STRING},
      {"GeographicLib", GEOGRAPHICLIB_VERSION_STRING},
      {"OpenCV", CV_VERSION},
      {"oneTBB", dotted(TBB_VERSION_MAJOR, TBB_VERSION_MINOR, 0)},
      {"nlohmann-json", dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                               NLOHMANN_JSON_VERSION_PATCH)},
  };
}

}  // namespace umf
