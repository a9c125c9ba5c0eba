#include "export/las.h"

#include "common/atomic_file.h"
#include "common/input_file.h"
#include "io/time_base.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "common/versions.h"

namespace umf::exporter {
namespace {

constexpr uint16_t kHeaderSize = 375;
constexpr uint16_t kVlrHeaderSize = 54;
constexpr uint16_t kGlobalEncodingAdjustedGps = 1u << 0;
constexpr uint16_t kGlobalEncodingWkt = 1u << 4;

template <class T>
void put(std::vector<uint8_t>& out, T value) {
  const size_t at = out.size();  // little-endian host (x86-64), as LAS wants
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

void putText(std::vector<uint8_t>& out, const std::string& text, size_t width) {
  for (size_t i = 0; i < width; ++i) out.push_back(i < text.size() ? uint8_t(text[i]) : 0);
}

template <class T>
T get(const uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

std::string getText(const uint8_t* p, size_t width) {
  std::string s(reinterpret_cast<const char*>(p), width);
  return s.substr(0, s.find('\0'));
}

std::vector<uint8_t> vlr(const std::string& user_id, uint16_t record_id,
                         const std::string& description, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out;
  put<uint16_t>(out, 0);
  putText(out, user_id, 16);
  put<uint16_t>(out, record_id);
  put<uint16_t>(out, uint16_t(payload.size()));
  putText(out, description, 32);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

// One Extra Bytes descriptor (LAS 1.4 R15, 192 bytes): a float32 "residual" in metres.
std::vector<uint8_t> residualDescriptor() {
  std::vector<uint8_t> d;
  put<uint16_t>(d, 0);  // reserved
  d.push_back(9);       // data type 9 = float
  d.push_back(0);       // options: no no_data / min / max / scale / offset
  putText(d, "residual", 32);
  d.insert(d.end(), 4, 0);       // unused
  d.insert(d.end(), 24 * 5, 0);  // no_data, min, max, scale, offset
  putText(d, "point-to-plane residual (m)", 32);
  return d;
}

}  // namespace

double unixToAdjustedGps(double unix_seconds) {
  return io::toGpsTime(io::TimeBase{}, unix_seconds).gps_s - 1e9;
}

Expected<std::unique_ptr<LasWriter>> LasWriter::open(const std::string& path,
                                                     const LasOptions& options) {
  std::unique_ptr<LasWriter> w(new LasWriter);
  w->path_ = path;
  w->options_ = options;
  if (!(options.scale > 0))
    return fail(ErrorCode::InvalidArgument, "LAS scale must be positive", path);
  auto atomic = AtomicFile::create(path);
  if (!atomic) return tl::unexpected(atomic.error());
  w->atomic_ = std::move(*atomic);
  w->file_ = w->atomic_->stream();
  w->record_length_ = uint16_t(36 + (options.residual_extra_bytes ? 4 : 0));
  w->min_ = Eigen::Vector3d::Constant(INFINITY);
  w->max_ = Eigen::Vector3d::Constant(-INFINITY);
  std::vector<uint8_t> vlrs;
  if (!options.wkt.empty()) {
    std::vector<uint8_t> wkt(options.wkt.begin(), options.wkt.end());
    wkt.push_back(0);
    const auto v = vlr("LASF_Projection", 2112, "OGC WKT coordinate system", wkt);
    vlrs.insert(vlrs.end(), v.begin(), v.end());
    ++w->vlr_count_;
  }
  if (options.residual_extra_bytes) {
    const auto v = vlr("LASF_Spec", 4, "Extra Bytes", residualDescriptor());
    vlrs.insert(vlrs.end(), v.begin(), v.end());
    ++w->vlr_count_;
  }
  w->point_offset_ = uint32_t(kHeaderSize + vlrs.size());
  if (auto ok = w->writeHeader(); !ok) return tl::unexpected(ok.error());
  if (!vlrs.empty() && std::fwrite(vlrs.data(), 1, vlrs.size(), w->file_) != vlrs.size())
    return fail(ErrorCode::WriteFailed, "cannot write the VLRs", path);
  return w;
}

LasWriter::~LasWriter() = default;  // an unclosed writer's temporary is removed

Expected<void> LasWriter::writeHeader() {
  std::vector<uint8_t> h;
  h.reserve(kHeaderSize);
  putText(h, "LASF", 4);
  put<uint16_t>(h, options_.file_source_id);
  put<uint16_t>(h, uint16_t((options_.adjusted_standard_time ? kGlobalEncodingAdjustedGps : 0) |
                            (options_.wkt.empty() ? 0 : kGlobalEncodingWkt)));
  h.insert(h.end(), 16, 0);  // project GUID
  h.push_back(1), h.push_back(4);
  putText(h, options_.system_identifier, 32);
  putText(h, "UAV-MapFusion " + projectVersion(), 32);
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  put<uint16_t>(h, uint16_t(utc.tm_yday + 1));
  put<uint16_t>(h, uint16_t(utc.tm_year + 1900));
  put<uint16_t>(h, kHeaderSize);
  put<uint32_t>(h, point_offset_);
  put<uint32_t>(h, vlr_count_);
  h.push_back(7);
  put<uint16_t>(h, record_length_);
  put<uint32_t>(h, 0);                              // legacy point count: 0 for format 7
  for (int k = 0; k < 5; ++k) put<uint32_t>(h, 0);  // legacy counts by return
  for (int k = 0; k < 3; ++k) put<double>(h, options_.scale);
  for (int k = 0; k < 3; ++k) put<double>(h, options_.offset[k]);
  const bool any = count_ > 0;
  for (int k = 0; k < 3; ++k) {
    put<double>(h, any ? max_[k] : 0.0);
    put<double>(h, any ? min_[k] : 0.0);
  }
  put<uint64_t>(h, 0);  // waveform data
  put<uint64_t>(h, 0);  // first EVLR
  put<uint32_t>(h, 0);  // EVLR count
  put<uint64_t>(h, count_);
  for (uint64_t n : by_return_) put<uint64_t>(h, n);
  if (std::fseek(file_, 0, SEEK_SET) != 0 || std::fwrite(h.data(), 1, h.size(), file_) != h.size())
    return fail(ErrorCode::WriteFailed, "cannot write the LAS header", path_);
  return {};
}

bool LasWriter::representable(const Eigen::Vector3d& xyz) const {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(xyz[k]) ||
        std::abs(std::round((xyz[k] - options_.offset[k]) / options_.scale)) > 2147483647.0)
      return false;
  return true;
}

bool LasWriter::encode(const LasPoint& p, LasChunk& chunk) const {
  if (!p.xyz.allFinite()) {
    chunk.error = fail(ErrorCode::NonFinite, "is not finite", path_).value();
    return false;
  }
  int32_t q[3];
  for (int k = 0; k < 3; ++k) {
    const double steps = std::round((p.xyz[k] - options_.offset[k]) / options_.scale);
    if (std::abs(steps) > 2147483647.0) {
      chunk.error = fail(ErrorCode::BadValue,
                         "has a coordinate outside the int32 range of scale/offset", path_)
                        .value();
      return false;
    }
    q[k] = int32_t(steps);
    // Header bounds from the quantised coordinates, as readers will see them.
    const double stored = options_.offset[k] + q[k] * options_.scale;
    chunk.min[k] = std::min(chunk.min[k], stored);
    chunk.max[k] = std::max(chunk.max[k], stored);
  }
  auto& buffer = chunk.bytes;
  for (int32_t v : q) put<int32_t>(buffer, v);
  put<uint16_t>(buffer, p.intensity);
  buffer.push_back(uint8_t(1 | (1 << 4)));          // return 1 of 1
  buffer.push_back(uint8_t(p.overlap ? 0x08 : 0));  // classification flags: overlap bit
  buffer.push_back(p.classification);
  buffer.push_back(0);      // user data
  put<int16_t>(buffer, 0);  // scan angle
  put<uint16_t>(buffer, p.source_id);
  put<double>(buffer, p.gps_time);
  put<uint16_t>(buffer, p.red);
  put<uint16_t>(buffer, p.green);
  put<uint16_t>(buffer, p.blue);
  if (options_.residual_extra_bytes) put<float>(buffer, p.residual);
  ++chunk.count;
  return true;
}

LasChunk LasWriter::encodeChunk(std::span<const LasPoint> points) const {
  LasChunk chunk;
  chunk.bytes.reserve(points.size() * record_length_);
  for (const auto& p : points)
    if (!encode(p, chunk)) {
      chunk.error_index = chunk.count;
      break;
    }
  return chunk;
}

Expected<void> LasWriter::append(const LasChunk& chunk) {
  if (!file_) return fail(ErrorCode::WriteFailed, "writer is closed", path_);
  // A scan's points cost one fwrite, not one each (the empty chunk of an empty part none:
  // fwrite takes no null).
  if (!chunk.bytes.empty() &&
      std::fwrite(chunk.bytes.data(), 1, chunk.bytes.size(), file_) != chunk.bytes.size())
    return fail(ErrorCode::WriteFailed,
                "write error after " + std::to_string(count_) + " points (disk full?)", path_);
  const uint64_t before = count_;
  count_ += chunk.count, by_return_[0] += chunk.count;
  min_ = min_.cwiseMin(chunk.min), max_ = max_.cwiseMax(chunk.max);
  if (chunk.error) {
    Error e = *chunk.error;
    e.message = "point " + std::to_string(before + chunk.error_index) + " " + e.message;
    return tl::unexpected(e);
  }
  return {};
}

Expected<void> LasWriter::write(const LasPoint& p) {
  return write(std::span<const LasPoint>(&p, 1));
}

Expected<void> LasWriter::write(std::span<const LasPoint> points) {
  return append(encodeChunk(points));
}

Expected<void> LasWriter::close() {
  if (!file_) return {};
  auto ok = writeHeader();
  file_ = nullptr;
  if (!ok) {
    atomic_.reset();  // removes the temporary
    return ok;
  }
  auto committed = atomic_->commit();
  atomic_.reset();
  return committed;
}

Expected<LasData> readLas(const std::string& path) {
  if (auto file = checkInputFile(path); !file) return tl::unexpected(file.error());
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  if (bytes.size() < 227 || std::memcmp(bytes.data(), "LASF", 4) != 0)
    return fail(ErrorCode::BadHeader, "not a LAS file (no LASF signature)", path);
  LasData data;
  auto& h = data.header;
  const uint8_t* b = bytes.data();
  h.file_source_id = get<uint16_t>(b + 4);
  h.global_encoding = get<uint16_t>(b + 6);
  h.version_major = b[24], h.version_minor = b[25];
  h.system_identifier = getText(b + 26, 32);
  h.generating_software = getText(b + 58, 32);
  const uint16_t header_size = get<uint16_t>(b + 94);
  const uint32_t point_offset = get<uint32_t>(b + 96);
  const uint32_t vlr_count = get<uint32_t>(b + 100);
  const uint8_t raw_format = b[104];
  if (raw_format & 0xC0)
    return fail(ErrorCode::BadHeader, "LAZ-compressed points are not supported; decompress first",
                path);
  h.point_format = raw_format & 0x3f;
  h.record_length = get<uint16_t>(b + 105);
  h.point_count = get<uint32_t>(b + 107);
  for (int k = 0; k < 3; ++k) {
    h.scale[k] = get<double>(b + 131 + 8 * k);
    h.offset[k] = get<double>(b + 155 + 8 * k);
    h.max[k] = get<double>(b + 179 + 16 * k);
    h.min[k] = get<double>(b + 187 + 16 * k);
  }
  if (h.version_minor >= 4 && header_size >= 375) h.point_count = get<uint64_t>(b + 247);
  if (h.point_format > 10)
    return fail(ErrorCode::BadHeader, "unknown point format " + std::to_string(h.point_format),
                path);
  if (header_size < 227 || header_size > bytes.size())
    return fail(ErrorCode::BadHeader,
                "header size " + std::to_string(header_size) + " is impossible", path, -1, 94);
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(h.scale[k]) || h.scale[k] == 0 || !std::isfinite(h.offset[k]))
      return fail(ErrorCode::BadHeader, "scale / offset not finite and non-zero", path, -1, 131);
  size_t at = header_size;
  for (uint32_t v = 0; v < vlr_count && at + kVlrHeaderSize <= bytes.size(); ++v) {
    const std::string user = getText(b + at + 2, 16);
    const uint16_t record = get<uint16_t>(b + at + 18), length = get<uint16_t>(b + at + 20);
    if (user == "LASF_Projection" && record == 2112 && at + kVlrHeaderSize + length <= bytes.size())
      h.wkt = getText(b + at + kVlrHeaderSize, length);
    at += kVlrHeaderSize + length;
  }
  const bool extended = h.point_format >= 6;
  const bool has_time = extended || h.point_format == 1 || h.point_format == 3 ||
                        h.point_format == 4 || h.point_format == 5;
  const bool has_rgb = h.point_format == 2 || h.point_format == 3 || h.point_format == 5 ||
                       h.point_format == 7 || h.point_format == 8 || h.point_format == 10;
  // Bytes each format's fields need (LAS 1.4 table of point data record formats).
  static const int kMinRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  if (h.record_length < kMinRecord[h.point_format])
    return fail(ErrorCode::BadHeader,
                "record length " + std::to_string(h.record_length) + " is shorter than format " +
                    std::to_string(h.point_format) + " needs (" +
                    std::to_string(kMinRecord[h.point_format]) + ")",
                path, -1, 105);
  if (point_offset < header_size || point_offset > bytes.size() ||
      h.point_count > (bytes.size() - point_offset) / h.record_length)
    return fail(ErrorCode::Truncated,
                "point data truncated: " + std::to_string(h.point_count) + " records announced",
                path, -1, int64_t(bytes.size()));
  data.points.resize(h.point_count);
  for (uint64_t i = 0; i < h.point_count; ++i) {
    const uint8_t* p = b + point_offset + i * h.record_length;
    LasPoint& out = data.points[i];
    for (int k = 0; k < 3; ++k) out.xyz[k] = h.offset[k] + get<int32_t>(p + 4 * k) * h.scale[k];
    out.intensity = get<uint16_t>(p + 12);
    if (extended) {
      out.overlap = (p[15] & 0x08) != 0;
      out.classification = p[16];
      out.source_id = get<uint16_t>(p + 20);
      out.gps_time = get<double>(p + 22);
      if (has_rgb)
        out.red = get<uint16_t>(p + 30), out.green = get<uint16_t>(p + 32),
        out.blue = get<uint16_t>(p + 34);
    } else {
      out.classification = p[15] & 0x1f;
      out.source_id = get<uint16_t>(p + 18);
      if (has_time) out.gps_time = get<double>(p + 20);
      const int rgb_at = has_time ? 28 : 20;
      if (has_rgb)
        out.red = get<uint16_t>(p + rgb_at), out.green = get<uint16_t>(p + rgb_at + 2),
        out.blue = get<uint16_t>(p + rgb_at + 4);
    }
  }
  return data;
}

}  // namespace umf::exporter
