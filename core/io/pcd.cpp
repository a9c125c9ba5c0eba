#include "io/pcd.h"

#include "common/input_file.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace umf::io {
namespace {

// Sane caps: a LiDAR scan has millions of points at most, a record a few hundred bytes.
constexpr int64_t kMaxPcdPoints = int64_t(1) << 31;
constexpr int64_t kMaxPointBytes = 1 << 16;
constexpr int kMaxHeaderLines = 64;

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  int64_t width = -1, height = -1, points = -1;
  std::string data;
  int64_t data_offset = 0;  // byte where the point data begins
  int64_t lines = 0;
  int64_t point_bytes = 0;       // bytes of one point record
  std::vector<int64_t> offsets;  // byte of each field inside a record
  int index(const std::string& name) const {
    for (size_t k = 0; k < fields.size(); ++k)
      if (fields[k] == name) return int(k);
    return -1;
  }
};

// Reads the integers of one header line; false when a token is not an integer.
bool integers(std::istringstream& words, std::vector<int>& out) {
  std::string token;
  while (words >> token) {
    int64_t v = 0;
    if (!parseInteger(token, -1000000, 1000000, v)) return false;
    out.push_back(int(v));
  }
  return true;
}

Expected<void> checkFields(PcdHeader& h, const std::string& path) {
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.fields.empty() || h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() ||
      h.counts.size() != h.fields.size())
    return fail(ErrorCode::BadHeader, "FIELDS, SIZE, TYPE and COUNT disagree in length", path);
  for (size_t k = 0; k < h.fields.size(); ++k) {
    const std::string& name = h.fields[k];
    const int size = h.sizes[k];
    const char type = h.types[k];
    if (type != 'F' && type != 'I' && type != 'U')
      return fail(ErrorCode::BadHeader,
                  "field '" + name + "' has TYPE '" + type + "' (expected F, I or U)", path);
    if (size != 1 && size != 2 && size != 4 && size != 8)
      return fail(ErrorCode::BadHeader,
                  "field '" + name + "' has SIZE " + std::to_string(size) + " (1, 2, 4 or 8)",
                  path);
    if (type == 'F' && size != 4 && size != 8)
      return fail(ErrorCode::BadHeader,
                  "field '" + name + "' is a float of SIZE " + std::to_string(size), path);
    if (h.counts[k] < 1)
      return fail(ErrorCode::BadHeader,
                  "field '" + name + "' has COUNT " + std::to_string(h.counts[k]) + " (at least 1)",
                  path);
    h.offsets.push_back(h.point_bytes);
    h.point_bytes += int64_t(size) * h.counts[k];
    if (h.point_bytes > kMaxPointBytes)
      return fail(ErrorCode::BadHeader, "a point record over 64 KB: SIZE / COUNT corrupt", path);
  }
  for (const char* axis : {"x", "y", "z"})
    if (h.index(axis) < 0)
      return fail(ErrorCode::BadHeader, std::string("no '") + axis + "' field", path);
  return {};
}

Expected<void> checkDimensions(PcdHeader& h, const std::string& path) {
  if (h.width < 0 || h.height < 0)
    return fail(ErrorCode::BadHeader, "WIDTH / HEIGHT missing or negative", path);
  if (h.width > kMaxPcdPoints || h.height > kMaxPcdPoints ||
      (h.height > 0 && h.width > kMaxPcdPoints / h.height))
    return fail(ErrorCode::BadHeader, "WIDTH × HEIGHT over 2^31 points", path);
  if (h.points < 0) h.points = h.width * h.height;
  if (h.points != h.width * h.height)
    return fail(ErrorCode::BadHeader,
                "POINTS " + std::to_string(h.points) + " != WIDTH × HEIGHT " +
                    std::to_string(h.width * h.height),
                path);
  return {};
}

// Parses and validates the header so every error names the line or the byte.
Expected<PcdHeader> parseHeader(std::istream& in, const std::string& path) {
  PcdHeader h;
  LineReader reader(in, 4096);
  std::string line;
  while (reader.next(line)) {
    h.lines = reader.lineNumber();
    if (h.lines > kMaxHeaderLines)
      return fail(ErrorCode::BadHeader, "no DATA line in the first 64 lines", path, h.lines);
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    auto number = [&](int64_t& out) {
      std::string token;
      return words >> token && parseInteger(token, -1, kMaxPcdPoints, out);
    };
    bool ok = true;
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      std::string f;
      while (words >> f) h.fields.push_back(f);
    } else if (key == "SIZE") {
      ok = integers(words, h.sizes);
    } else if (key == "COUNT") {
      ok = integers(words, h.counts);
    } else if (key == "TYPE") {
      std::string t;
      while (words >> t) h.types.push_back(t.size() == 1 ? t[0] : '?');
    } else if (key == "WIDTH") {
      ok = number(h.width);
    } else if (key == "HEIGHT") {
      ok = number(h.height);
    } else if (key == "POINTS") {
      ok = number(h.points);
    } else if (key == "DATA") {
      words >> h.data;
      h.data_offset = int64_t(reader.bytesConsumed());
      break;
    } else {
      return fail(ErrorCode::BadHeader, "unknown header keyword '" + key + "'", path, h.lines);
    }
    if (!ok)
      return fail(ErrorCode::BadHeader, key + " needs whole numbers in range", path, h.lines);
  }
  if (reader.tooLong()) return fail(ErrorCode::BadHeader, "header line too long", path, h.lines);
  if (h.data.empty()) return fail(ErrorCode::BadHeader, "no DATA line in the header", path);
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    return fail(ErrorCode::BadHeader, "unknown DATA encoding '" + h.data + "'", path, h.lines);
  if (auto ok = checkFields(h, path); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkDimensions(h, path); !ok) return tl::unexpected(ok.error());
  return h;
}

// LZF (the codec of PCD's binary_compressed), every reference checked against the buffers.
bool lzfDecompress(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size) {
  const uint8_t* const in_end = in + in_size;
  uint8_t* op = out;
  uint8_t* const out_end = out + out_size;
  while (in < in_end) {
    size_t ctrl = *in++;
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const size_t run = ctrl + 1;
      if (size_t(in_end - in) < run || size_t(out_end - op) < run) return false;
      std::memcpy(op, in, run);
      op += run, in += run;
      continue;
    }
    size_t length = ctrl >> 5;  // back reference
    if (length == 7) {
      if (in >= in_end) return false;
      length += *in++;
    }
    if (in >= in_end) return false;
    const size_t distance = ((ctrl & 0x1f) << 8) + *in++ + 1;
    length += 2;
    if (distance > size_t(op - out) || size_t(out_end - op) < length) return false;
    const uint8_t* ref = op - distance;
    for (size_t k = 0; k < length; ++k) *op++ = *ref++;  // may overlap: byte by byte
  }
  return op == out_end;
}

double fieldValue(const uint8_t* p, char type, int size) {
  auto as = [p](auto value) {
    std::memcpy(&value, p, sizeof(value));
    return double(value);
  };
  if (type == 'F') return size == 4 ? as(float{}) : as(double{});
  if (type == 'I')
    return size == 1   ? as(int8_t{})
           : size == 2 ? as(int16_t{})
           : size == 4 ? as(int32_t{})
                       : as(int64_t{});
  return size == 1   ? as(uint8_t{})
         : size == 2 ? as(uint16_t{})
         : size == 4 ? as(uint32_t{})
                     : as(uint64_t{});
}

// Turns records (array of structures, h.point_bytes each) into the cloud.
Expected<PointCloud> cloudFromRecords(const PcdHeader& h, const std::vector<uint8_t>& records,
                                      bool allow_nonfinite, const std::string& path) {
  const int ix = h.index("x"), iy = h.index("y"), iz = h.index("z");
  const int ii = h.index("intensity");
  const int irgb = h.index("rgb") >= 0 ? h.index("rgb") : h.index("rgba");
  const bool rgb = irgb >= 0 && h.sizes[size_t(irgb)] == 4;
  PointCloud cloud;
  const size_t n = size_t(h.points);
  cloud.reserve(n);
  if (ii >= 0) cloud.intensity.reserve(n);
  if (rgb) cloud.rgb.reserve(n);
  auto value = [&](const uint8_t* record, int k) {
    return fieldValue(record + h.offsets[size_t(k)], h.types[size_t(k)], h.sizes[size_t(k)]);
  };
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* record = records.data() + i * size_t(h.point_bytes);
    const Eigen::Vector3f xyz(float(value(record, ix)), float(value(record, iy)),
                              float(value(record, iz)));
    if (!xyz.allFinite()) {
      if (allow_nonfinite) continue;
      return fail(ErrorCode::NonFinite,
                  "point " + std::to_string(i) + " has a non-finite coordinate", path);
    }
    cloud.points.push_back(xyz);
    if (ii >= 0) cloud.intensity.push_back(float(value(record, ii)));
    if (rgb) {
      uint32_t packed;
      std::memcpy(&packed, record + h.offsets[size_t(irgb)], 4);
      cloud.rgb.push_back(packed & 0xffffff);
    }
  }
  return cloud;
}

// Writes one parsed ASCII value into its place in the record, in the field's own type.
void storeValue(uint8_t* p, char type, int size, double v) {
  auto put = [p](auto value) { std::memcpy(p, &value, sizeof(value)); };
  if (type == 'F') return size == 4 ? put(float(v)) : put(v);
  // Integers out of the type's range saturate rather than overflow (UB).
  auto clamp = [v](auto lo, auto hi) {
    return std::isnan(v) ? 0.0 : std::min(std::max(v, double(lo)), double(hi));
  };
  if (type == 'I') {
    if (size == 1) return put(int8_t(clamp(INT8_MIN, INT8_MAX)));
    if (size == 2) return put(int16_t(clamp(INT16_MIN, INT16_MAX)));
    if (size == 4) return put(int32_t(clamp(INT32_MIN, INT32_MAX)));
    return put(int64_t(clamp(-9.2e18, 9.2e18)));
  }
  if (size == 1) return put(uint8_t(clamp(0, UINT8_MAX)));
  if (size == 2) return put(uint16_t(clamp(0, UINT16_MAX)));
  if (size == 4) return put(uint32_t(clamp(0, UINT32_MAX)));
  return put(uint64_t(clamp(0, 1.8e19)));
}

Expected<std::vector<uint8_t>> readAscii(std::istream& in, const PcdHeader& h, uint64_t file_size,
                                         const std::string& path) {
  int64_t values_per_point = 0;
  for (int c : h.counts) values_per_point += c;
  // Every value takes at least one byte: a header claiming more points than that lies, and
  // the records allocated below stay within a few times the file's size.
  const uint64_t available = file_size - uint64_t(h.data_offset);
  if (uint64_t(h.points) * uint64_t(values_per_point) > available)
    return fail(ErrorCode::Truncated,
                std::to_string(h.points) + " points declared but the file holds " +
                    std::to_string(available) + " bytes of ASCII data",
                path, -1, h.data_offset);
  std::vector<uint8_t> records(size_t(h.points * h.point_bytes));
  LineReader reader(in);
  std::string line, token;
  int64_t point = 0;
  while (point < h.points && reader.next(line)) {
    const int64_t line_number = h.lines + reader.lineNumber();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream words(line);
    uint8_t* record = records.data() + point * h.point_bytes;
    for (size_t k = 0; k < h.fields.size(); ++k)
      for (int c = 0; c < h.counts[k]; ++c) {
        if (!(words >> token))
          return fail(ErrorCode::BadValue,
                      "point " + std::to_string(point) + " has fewer than " +
                          std::to_string(values_per_point) + " values",
                      path, line_number);
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0')
          return fail(ErrorCode::BadValue,
                      "'" + token + "' (field " + h.fields[k] + ") is not a number", path,
                      line_number);
        storeValue(record + h.offsets[k] + int64_t(c) * h.sizes[k], h.types[k], h.sizes[k], v);
      }
    ++point;
  }
  if (reader.tooLong()) return tl::unexpected(reader.tooLongError(path));
  if (point < h.points)
    return fail(ErrorCode::Truncated,
                "ASCII data ends after " + std::to_string(point) + " of " +
                    std::to_string(h.points) + " points",
                path, h.lines + reader.lineNumber());
  return records;
}

Expected<std::vector<uint8_t>> readBinary(std::istream& in, const PcdHeader& h, uint64_t file_size,
                                          const std::string& path) {
  const uint64_t need = uint64_t(h.data_offset) + uint64_t(h.point_bytes) * uint64_t(h.points);
  if (file_size < need)
    return fail(ErrorCode::Truncated,
                "binary data truncated: " + std::to_string(h.points) + " points need " +
                    std::to_string(need) + " bytes, the file has " + std::to_string(file_size),
                path, -1, int64_t(file_size));
  std::vector<uint8_t> records(size_t(h.points * h.point_bytes));
  if (!in.read(reinterpret_cast<char*>(records.data()), std::streamsize(records.size())))
    return fail(ErrorCode::Truncated, "cannot read the binary data", path, -1, h.data_offset);
  return records;
}

Expected<std::vector<uint8_t>> readCompressed(std::istream& in, const PcdHeader& h,
                                              uint64_t file_size, const std::string& path) {
  uint32_t sizes[2] = {0, 0};  // compressed, uncompressed
  const uint64_t available = file_size - uint64_t(h.data_offset);
  if (available < 8 || !in.read(reinterpret_cast<char*>(sizes), 8))
    return fail(ErrorCode::Truncated, "binary_compressed data has no size words", path, -1,
                h.data_offset);
  const uint64_t expected = uint64_t(h.point_bytes) * uint64_t(h.points);
  if (sizes[1] != expected)
    return fail(ErrorCode::BadHeader,
                "binary_compressed declares " + std::to_string(sizes[1]) +
                    " uncompressed bytes, the header's points need " + std::to_string(expected),
                path, -1, h.data_offset + 4);
  if (sizes[0] > available - 8)
    return fail(ErrorCode::Truncated,
                "binary_compressed declares " + std::to_string(sizes[0]) +
                    " compressed bytes, the file holds " + std::to_string(available - 8),
                path, -1, h.data_offset);
  if (expected == 0) return std::vector<uint8_t>{};
  std::vector<uint8_t> packed(sizes[0]), fields(expected);
  if (!in.read(reinterpret_cast<char*>(packed.data()), std::streamsize(packed.size())) ||
      !lzfDecompress(packed.data(), packed.size(), fields.data(), fields.size()))
    return fail(ErrorCode::Truncated, "binary_compressed data does not decompress (corrupt LZF)",
                path, -1, h.data_offset + 8);
  // Compressed data is stored field by field (structure of arrays): interleave into records.
  std::vector<uint8_t> records(expected);
  size_t field_start = 0;
  for (size_t k = 0; k < h.fields.size(); ++k) {
    const size_t bytes = size_t(h.sizes[k]) * size_t(h.counts[k]);
    for (int64_t i = 0; i < h.points; ++i)
      std::memcpy(records.data() + size_t(i * h.point_bytes + h.offsets[k]),
                  fields.data() + field_start + size_t(i) * bytes, bytes);
    field_start += bytes * size_t(h.points);
  }
  return records;
}

}  // namespace

Expected<PointCloud> readPcd(const std::string& path, bool allow_nonfinite) {
  auto file_size = checkInputFile(path);
  if (!file_size) return tl::unexpected(file_size.error());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  auto header = parseHeader(in, path);
  if (!header) return tl::unexpected(header.error());
  in.clear();
  in.seekg(header->data_offset);
  Expected<std::vector<uint8_t>> records =
      header->data == "ascii"    ? readAscii(in, *header, *file_size, path)
      : header->data == "binary" ? readBinary(in, *header, *file_size, path)
                                 : readCompressed(in, *header, *file_size, path);
  if (!records) return tl::unexpected(records.error());
  return cloudFromRecords(*header, *records, allow_nonfinite, path);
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
