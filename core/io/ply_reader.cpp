#include "io/ply_reader.h"

#include "io/pcl_field_value.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/ply_io.h>

#include <cstring>
#include <filesystem>

namespace umf::io {

Expected<PlyCloud> readPly(const std::string& path) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::FileNotFound, "no such file", path);
  pcl::PCLPointCloud2 blob;
  pcl::PLYReader reader;
  try {
    if (reader.read(path, blob) < 0)
      return fail(ErrorCode::BadHeader, "PCL could not read this PLY file", path);
  } catch (const std::exception& e) {
    return fail(ErrorCode::BadHeader, std::string("PCL could not read this PLY file: ") + e.what(),
                path);
  }
  const pcl::PCLPointField* f[7] = {};
  const pcl::PCLPointField* packed = nullptr;  // PCL merges red/green/blue into one "rgb" field
  const char* names[7] = {"x", "y", "z", "intensity", "red", "green", "blue"};
  for (const auto& field : blob.fields)
    for (int k = 0; k < 7; ++k)
      if (field.name == names[k] || (k == 3 && field.name == "scalar_intensity")) f[k] = &field;
  for (const auto& field : blob.fields)
    if (field.name == "rgb" || field.name == "rgba") packed = &field;
  if (!f[0] || !f[1] || !f[2])
    return fail(ErrorCode::BadHeader, "no x / y / z vertex properties", path);
  PlyCloud cloud;
  const size_t n = size_t(blob.width) * blob.height;
  cloud.xyz.resize(n);
  if (f[3]) cloud.intensity.resize(n);
  const bool rgb = f[4] && f[5] && f[6];
  if (rgb || packed) cloud.rgb.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = blob.data.data() + i * blob.point_step;
    for (int k = 0; k < 3; ++k)
      cloud.xyz[i][k] = detail::pclFieldValue(p + f[k]->offset, f[k]->datatype);
    if (f[3]) cloud.intensity[i] = float(detail::pclFieldValue(p + f[3]->offset, f[3]->datatype));
    if (rgb)
      cloud.rgb[i] = uint32_t(detail::pclFieldValue(p + f[4]->offset, f[4]->datatype)) << 16 |
                     uint32_t(detail::pclFieldValue(p + f[5]->offset, f[5]->datatype)) << 8 |
                     uint32_t(detail::pclFieldValue(p + f[6]->offset, f[6]->datatype));
    else if (packed) {
      uint32_t value;
      std::memcpy(&value, p + packed->offset, 4);
      cloud.rgb[i] = value & 0xffffff;
    }
  }
  return cloud;
}

}  // namespace umf::io
