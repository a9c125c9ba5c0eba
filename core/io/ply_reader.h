#pragma once
// PLY clouds read through PCL (ascii or binary), with double-precision coordinates so
// georeferenced files keep their millimetres.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/error.h"

namespace umf::io {

struct PlyCloud {
  std::vector<Eigen::Vector3d> xyz;
  std::vector<float> intensity;  ///< from `intensity` or `scalar_intensity`, if present
  std::vector<uint32_t> rgb;     ///< packed 0xRRGGBB, if red/green/blue are present
};

Expected<PlyCloud> readPly(const std::string& path);

}  // namespace umf::io
