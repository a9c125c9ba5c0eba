#include "io/pcd.h"

#include "io/pcl_field_value.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace umf::io {
namespace {

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  int64_t width = -1, height = -1, points = -1;
  std::string data;
  int64_t data_offset = 0;  // byte where the point data begins
  int64_t lines = 0;
};

// Parses and validates the header so errors name the line; PCL then reads the data.
Expected<PcdHeader> parseHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  PcdHeader h;
  std::string line;
  while (std::getline(in, line)) {
    ++h.lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    auto ints = [&](std::vector<int>& out) {
      int v;
      while (words >> v) out.push_back(v);
    };
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      std::string f;
      while (words >> f) h.fields.push_back(f);
    } else if (key == "SIZE") {
      ints(h.sizes);
    } else if (key == "COUNT") {
      ints(h.counts);
    } else if (key == "TYPE") {
      std::string t;
      while (words >> t) h.types.push_back(t.empty() ? '?' : t[0]);
    } else if (key == "WIDTH") {
      words >> h.width;
    } else if (key == "HEIGHT") {
      words >> h.height;
    } else if (key == "POINTS") {
      words >> h.points;
    } else if (key == "DATA") {
      words >> h.data;
      h.data_offset = int64_t(in.tellg());
      break;
    } else {
      return fail(ErrorCode::BadHeader, "unknown header keyword '" + key + "'", path, h.lines);
    }
  }
  if (h.data.empty()) return fail(ErrorCode::BadHeader, "no DATA line in the header", path);
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    return fail(ErrorCode::BadHeader, "unknown DATA encoding '" + h.data + "'", path, h.lines);
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.fields.empty() || h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      h.counts.size() != h.fields.size())
    return fail(ErrorCode::BadHeader, "FIELDS, SIZE, TYPE and COUNT disagree in length", path);
  for (const char* axis : {"x", "y", "z"})
    if (std::find(h.fields.begin(), h.fields.end(), axis) == h.fields.end())
      return fail(ErrorCode::BadHeader, std::string("no '") + axis + "' field", path);
  if (h.width < 0 || h.height < 0)
    return fail(ErrorCode::BadHeader, "WIDTH / HEIGHT missing or negative", path);
  if (h.points < 0) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    return fail(ErrorCode::BadHeader,
                "POINTS " + std::to_string(h.points) + " != WIDTH × HEIGHT " +
                    std::to_string(h.width * h.height),
                path);
  if (h.data == "binary") {
    int64_t point_bytes = 0;
    for (size_t k = 0; k < h.fields.size(); ++k) point_bytes += int64_t(h.sizes[k]) * h.counts[k];
    const int64_t need = h.data_offset + point_bytes * h.points;
    const int64_t have = int64_t(std::filesystem::file_size(path));
    if (have < need)
      return fail(ErrorCode::Truncated,
                  "binary data truncated: " + std::to_string(h.points) + " points need " +
                      std::to_string(need) + " bytes, the file has " + std::to_string(have),
                  path, -1, have);
  }
  return h;
}

}  // namespace

Expected<PointCloud> readPcd(const std::string& path, bool allow_nonfinite) {
  if (!std::filesystem::exists(path)) return fail(ErrorCode::FileNotFound, "no such file", path);
  auto header = parseHeader(path);
  if (!header) return tl::unexpected(header.error());
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(path, blob) < 0)
    return fail(ErrorCode::Truncated, "PCL could not decode the " + header->data + " point data",
                path, -1, header->data_offset);
  const pcl::PCLPointField *fx = nullptr, *fy = nullptr, *fz = nullptr, *fi = nullptr,
                           *frgb = nullptr;
  for (const auto& f : blob.fields) {
    if (f.name == "x") fx = &f;
    if (f.name == "y") fy = &f;
    if (f.name == "z") fz = &f;
    if (f.name == "intensity") fi = &f;
    if (f.name == "rgb" || f.name == "rgba") frgb = &f;
  }
  PointCloud cloud;
  const size_t n = size_t(blob.width) * blob.height;
  cloud.reserve(n);
  if (fi) cloud.intensity.reserve(n);
  if (frgb) cloud.rgb.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = blob.data.data() + i * blob.point_step;
    const Eigen::Vector3f xyz(float(detail::pclFieldValue(p + fx->offset, fx->datatype)),
                              float(detail::pclFieldValue(p + fy->offset, fy->datatype)),
                              float(detail::pclFieldValue(p + fz->offset, fz->datatype)));
    if (!xyz.allFinite()) {
      if (allow_nonfinite) continue;
      return fail(ErrorCode::NonFinite,
                  "point " + std::to_string(i) + " has a non-finite coordinate", path);
    }
    cloud.points.push_back(xyz);
    if (fi) cloud.intensity.push_back(float(detail::pclFieldValue(p + fi->offset, fi->datatype)));
    if (frgb) {
      uint32_t packed;
      std::memcpy(&packed, p + frgb->offset, 4);
      cloud.rgb.push_back(packed & 0xffffff);
    }
  }
  return cloud;
}

Expected<void> writePcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  if (cloud.empty()) {
    // PCL refuses to write an empty cloud; a scan over water has no return and is still a scan.
    std::ofstream out(path);
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
           "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
           "POINTS 0\nDATA "
        << (encoding == PcdEncoding::Ascii ? "ascii" : "binary") << "\n";
    if (!out) return fail(ErrorCode::WriteFailed, "cannot write the PCD file", path);
    return {};
  }
  pcl::PointCloud<pcl::PointXYZI> xyzi;
  pcl::PointCloud<pcl::PointXYZRGB> xyzrgb;
  int status = 0;
  pcl::PCDWriter writer;
  try {
    if (cloud.hasRgb()) {
      xyzrgb.resize(cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) {
        auto& q = xyzrgb[i];
        q.x = cloud.points[i].x(), q.y = cloud.points[i].y(), q.z = cloud.points[i].z();
        q.rgba = 0xff000000u | cloud.rgb[i];
      }
      status = encoding == PcdEncoding::Ascii    ? writer.writeASCII(path, xyzrgb)
               : encoding == PcdEncoding::Binary ? writer.writeBinary(path, xyzrgb)
                                                 : writer.writeBinaryCompressed(path, xyzrgb);
    } else {
      xyzi.resize(cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) {
        auto& q = xyzi[i];
        q.x = cloud.points[i].x(), q.y = cloud.points[i].y(), q.z = cloud.points[i].z();
        q.intensity = cloud.hasIntensity() ? cloud.intensity[i] : 0.f;
      }
      status = encoding == PcdEncoding::Ascii    ? writer.writeASCII(path, xyzi)
               : encoding == PcdEncoding::Binary ? writer.writeBinary(path, xyzi)
                                                 : writer.writeBinaryCompressed(path, xyzi);
    }
  } catch (const std::exception& e) {  // PCL throws pcl::IOException when it cannot open
    return fail(ErrorCode::WriteFailed, std::string("cannot write: ") + e.what(), path);
  }
  if (status != 0) return fail(ErrorCode::WriteFailed, "PCL could not write the PCD file", path);
  return {};
}

}  // namespace umf::io
