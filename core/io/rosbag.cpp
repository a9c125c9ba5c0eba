#include "io/rosbag.h"

#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/input_file.h"

namespace umf::io {
namespace {

struct Record {
  std::map<std::string, std::string> header;
  const uint8_t* data = nullptr;
  size_t data_size = 0;
  uint8_t op() const {
    auto it = header.find("op");
    return it == header.end() || it->second.empty() ? 0 : uint8_t(it->second[0]);
  }
  template <class T>
  T field(const std::string& name) const {
    T value{};
    auto it = header.find(name);
    if (it != header.end() && it->second.size() >= sizeof(T))
      std::memcpy(&value, it->second.data(), sizeof(T));
    return value;
  }
};

template <class T>
bool take(const uint8_t*& p, const uint8_t* end, T& value) {
  if (size_t(end - p) < sizeof(T)) return false;
  std::memcpy(&value, p, sizeof(T));
  p += sizeof(T);
  return true;
}

// Parses "len name=value" fields.
bool parseHeader(const uint8_t* p, size_t size, std::map<std::string, std::string>& out) {
  const uint8_t* end = p + size;
  while (p < end) {
    uint32_t len;
    if (!take(p, end, len) || size_t(end - p) < len) return false;
    const std::string field(reinterpret_cast<const char*>(p), len);
    p += len;
    const auto eq = field.find('=');
    if (eq == std::string::npos) return false;
    out[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return true;
}

// One record at `p`; advances `p`. False (with the reason) on truncation.
bool nextRecord(const uint8_t*& p, const uint8_t* end, Record& r, std::string& why) {
  uint32_t header_len, data_len;
  if (!take(p, end, header_len) || size_t(end - p) < header_len)
    return why = "record header truncated", false;
  r.header.clear();
  if (!parseHeader(p, header_len, r.header)) return why = "malformed record header", false;
  p += header_len;
  if (!take(p, end, data_len) || size_t(end - p) < data_len)
    return why = "record data truncated", false;
  r.data = p, r.data_size = data_len;
  p += data_len;
  return true;
}

// Caps that keep a hostile bag from costing memory: real chunks are ~768 KB, real records far
// under the header cap. A chunk may not claim to grow more than kMaxChunkRatio times.
constexpr uint32_t kMaxRecordHeaderBytes = 1u << 20;
constexpr uint64_t kMaxChunkBytes = 256ull << 20;
constexpr uint64_t kMaxChunkRatio = 1000;
constexpr uint64_t kMaxTotalDecompressedBytes = 64ull << 30;

Expected<void> checkChunkSize(const std::string& kind, size_t size, uint64_t declared,
                              const std::string& path, int64_t offset) {
  auto refuse = [&](const std::string& why) {
    return fail(ErrorCode::BadValue, "chunk " + why, path, -1, offset);
  };
  if (declared > kMaxChunkBytes)
    return refuse("declares " + std::to_string(declared) + " bytes, over the 256 MB cap");
  if (kind == "none" && declared != size)
    return refuse("declares " + std::to_string(declared) + " bytes but holds " +
                  std::to_string(size) + " uncompressed");
  if (declared > uint64_t(size) * kMaxChunkRatio + 4096)
    return refuse("claims to grow from " + std::to_string(size) + " to " +
                  std::to_string(declared) + " bytes (corrupt size field)");
  return {};
}

Expected<std::vector<uint8_t>> decompress(const std::string& kind, const uint8_t* data, size_t size,
                                          uint32_t expected, const std::string& path,
                                          int64_t offset) {
  if (auto ok = checkChunkSize(kind, size, expected, path, offset); !ok)
    return tl::unexpected(ok.error());
  if (kind == "none") return std::vector<uint8_t>(data, data + size);
  std::vector<uint8_t> out(expected);
  if (kind == "bz2") {
    unsigned int length = expected;
    const int rc = BZ2_bzBuffToBuffDecompress(
        reinterpret_cast<char*>(out.data()), &length,
        const_cast<char*>(reinterpret_cast<const char*>(data)), (unsigned int)size, 0, 0);
    if (rc != BZ_OK || length != expected)
      return fail(ErrorCode::Truncated,
                  "bz2 chunk does not decompress (code " + std::to_string(rc) + ")", path, -1,
                  offset);
    return out;
  }
  if (kind == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      return fail(ErrorCode::BadValue, "lz4 context", path, -1, offset);
    size_t out_size = expected, in_size = size;
    const size_t rc = LZ4F_decompress(ctx, out.data(), &out_size, data, &in_size, nullptr);
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(rc) || out_size != expected)
      return fail(ErrorCode::Truncated, "lz4 chunk does not decompress", path, -1, offset);
    return out;
  }
  return fail(ErrorCode::BadValue, "unknown chunk compression '" + kind + "'", path, -1, offset);
}

// Reads a bag record by record from disk: only one chunk is ever in memory.
class BagStream {
 public:
  BagStream(std::ifstream& in, uint64_t file_size) : in_(in), file_size_(file_size) {}
  uint64_t position() const { return position_; }
  bool atEnd() const { return position_ >= file_size_; }
  void seek(uint64_t position) {
    position_ = position;
    in_.seekg(std::streamoff(position));
  }

  // The record's header fields and its data (read only when `want_data`; skipped otherwise).
  bool next(Record& r, std::vector<uint8_t>& data, bool want_data_for_all, std::string& why) {
    uint32_t header_len = 0, data_len = 0;
    if (!readBytes(&header_len, 4)) return why = "record header truncated", false;
    if (header_len > kMaxRecordHeaderBytes || header_len > remaining())
      return why = "record header length " + std::to_string(header_len) + " is impossible", false;
    header_.resize(header_len);
    if (!readBytes(header_.data(), header_len)) return why = "record header truncated", false;
    r.header.clear();
    if (!parseHeader(header_.data(), header_len, r.header))
      return why = "malformed record header", false;
    if (!readBytes(&data_len, 4)) return why = "record data length truncated", false;
    if (data_len > remaining()) return why = "record data truncated", false;
    const uint8_t op = r.op();
    const bool wanted = want_data_for_all || op == 0x05 || op == 0x07 || op == 0x02;
    if (!wanted || data_len > kMaxChunkBytes) {
      seek(position_ + data_len);
      r.data = nullptr, r.data_size = 0;
      return true;
    }
    data.resize(data_len);
    if (!readBytes(data.data(), data_len)) return why = "record data truncated", false;
    r.data = data.data(), r.data_size = data_len;
    return true;
  }

 private:
  uint64_t remaining() const { return file_size_ > position_ ? file_size_ - position_ : 0; }
  bool readBytes(void* out, uint64_t n) {
    if (n > remaining()) return false;
    in_.read(static_cast<char*>(out), std::streamsize(n));
    if (!in_) return false;
    position_ += n;
    return true;
  }
  std::ifstream& in_;
  uint64_t file_size_;
  uint64_t position_ = 0;
  std::vector<uint8_t> header_;
};

struct Connection {
  std::string topic, type;
};

struct NavSatFix {
  double t_s;
  int8_t status;
  double lat, lon, alt;
  double covariance[9];
  uint8_t covariance_type;
};

bool parseNavSatFix(const uint8_t* p, size_t size, double record_time, NavSatFix& fix) {
  const uint8_t* end = p + size;
  uint32_t seq, sec, nsec, frame_len;
  if (!take(p, end, seq) || !take(p, end, sec) || !take(p, end, nsec) || !take(p, end, frame_len))
    return false;
  if (size_t(end - p) < frame_len) return false;
  p += frame_len;
  uint16_t service;
  if (!take(p, end, fix.status) || !take(p, end, service)) return false;
  if (!take(p, end, fix.lat) || !take(p, end, fix.lon) || !take(p, end, fix.alt)) return false;
  for (double& c : fix.covariance)
    if (!take(p, end, c)) return false;
  if (!take(p, end, fix.covariance_type)) return false;
  fix.t_s = (sec || nsec) ? sec + 1e-9 * nsec : record_time;
  return true;
}

}  // namespace

FixType fixFromDjiSolution(int solution) {
  if (solution == 50) return FixType::RtkFixed;
  if (solution >= 17 && solution <= 48) return FixType::RtkFloat;
  if (solution == 16) return FixType::Single;
  return FixType::Invalid;
}

Expected<RosbagRtk> readRosbagRtk(const std::string& path, const RosbagRtkOptions& options) {
  auto file_size = checkInputFile(path);
  if (!file_size) return tl::unexpected(file_size.error());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  static const char kMagic[] = "#ROSBAG V2.0\n";
  char magic[13] = {};
  if (*file_size < 13 || !in.read(magic, 13) || std::memcmp(magic, kMagic, 13) != 0)
    return fail(ErrorCode::BadHeader, "not a ROS bag 2.0 (no '#ROSBAG V2.0' line)", path, 1);
  RosbagRtk out;
  std::map<uint32_t, Connection> connections;
  std::vector<std::pair<uint32_t, NavSatFix>> fixes;                   // connection, fix
  std::vector<std::pair<uint32_t, std::pair<double, int>>> solutions;  // connection, (t, type)

  // Handles connection and message records (top level or inside a chunk).
  auto handle = [&](const Record& r) {
    if (r.op() == 0x07) {
      std::map<std::string, std::string> fields;
      parseHeader(r.data, r.data_size, fields);
      connections[r.field<uint32_t>("conn")] = {
          r.header.count("topic") ? r.header.at("topic") : fields["topic"], fields["type"]};
    } else if (r.op() == 0x02) {
      const uint32_t conn = r.field<uint32_t>("conn");
      const uint64_t time = r.field<uint64_t>("time");
      const double record_time = double(uint32_t(time)) + 1e-9 * double(uint32_t(time >> 32));
      const auto it = connections.find(conn);
      if (it == connections.end()) return;
      ++out.messages;
      if (it->second.type == "sensor_msgs/NavSatFix") {
        NavSatFix fix{};
        if (parseNavSatFix(r.data, r.data_size, record_time, fix)) fixes.emplace_back(conn, fix);
      } else if (it->second.type == "std_msgs/UInt8" && r.data_size >= 1) {
        solutions.push_back({conn, {record_time, int(r.data[0])}});
      }
    }
  };
  BagStream stream(in, *file_size);
  stream.seek(13);
  Record record;
  std::vector<uint8_t> record_data;
  uint64_t decompressed_total = 0;
  std::string why;
  while (!stream.atEnd()) {
    const int64_t offset = int64_t(stream.position());
    if (!stream.next(record, record_data, false, why))
      return fail(ErrorCode::Truncated, why, path, -1, offset);
    if (record.op() == 0x05) {
      ++out.chunks;
      auto data =
          decompress(record.header.count("compression") ? record.header.at("compression") : "none",
                     record.data, record.data_size, record.field<uint32_t>("size"), path, offset);
      if (!data) return tl::unexpected(data.error());
      decompressed_total += data->size();
      if (decompressed_total > kMaxTotalDecompressedBytes)
        return fail(ErrorCode::BadValue, "chunks decompress to more than 64 GB", path, -1, offset);
      const uint8_t* q = data->data();
      const uint8_t* q_end = q + data->size();
      Record inner;
      while (q < q_end) {
        if (!nextRecord(q, q_end, inner, why))
          return fail(ErrorCode::Truncated, "inside a chunk: " + why, path, -1, offset);
        handle(inner);
      }
    } else {
      handle(record);
    }
  }
  // Choose the topics.
  auto pick = [&](const std::string& type, const std::string& wanted,
                  const std::string& hint) -> std::optional<uint32_t> {
    std::optional<uint32_t> first;
    for (const auto& [id, c] : connections) {
      if (c.type != type) continue;
      if (!wanted.empty()) {
        if (c.topic == wanted) return id;
        continue;
      }
      if (c.topic.find(hint) != std::string::npos) return id;
      if (!first) first = id;
    }
    return wanted.empty() && hint != "rtk_info_position" ? first : std::nullopt;
  };
  const auto fix_conn = pick("sensor_msgs/NavSatFix", options.fix_topic, "rtk");
  if (!fix_conn)
    return fail(ErrorCode::BadValue, "no sensor_msgs/NavSatFix topic in the bag", path);
  const auto solution_conn = pick("std_msgs/UInt8", options.solution_topic, "rtk_info_position");
  out.fix_topic = connections[*fix_conn].topic;
  if (solution_conn) out.solution_topic = connections[*solution_conn].topic;
  std::vector<std::pair<double, int>> solution_series;
  for (const auto& [conn, s] : solutions)
    if (solution_conn && conn == *solution_conn) solution_series.push_back(s);
  std::sort(solution_series.begin(), solution_series.end());
  for (const auto& [conn, f] : fixes) {
    if (conn != *fix_conn) continue;
    RtkSample s;
    s.t_s = f.t_s;
    s.position = {f.lat, f.lon,
                  f.alt + (options.altitude_is_msl ? options.geoid_separation_m : 0.0)};
    s.fix = f.status < 0    ? FixType::Invalid
            : f.status == 0 ? FixType::Single
            : f.status == 1 ? FixType::Dgnss
                            : FixType::RtkFixed;
    if (!solution_series.empty()) {
      // The latest solution type at or before the fix, within a second.
      auto it = std::upper_bound(solution_series.begin(), solution_series.end(),
                                 std::make_pair(f.t_s + 1e-6, 1 << 30));
      if (it != solution_series.begin() && f.t_s - std::prev(it)->first < 1.0)
        s.fix = fixFromDjiSolution(std::prev(it)->second);
    }
    if (f.covariance_type > 0 && f.covariance[0] > 0 && f.covariance[8] > 0) {
      s.sigma_h_m = std::sqrt(0.5 * (f.covariance[0] + f.covariance[4]));
      s.sigma_v_m = std::sqrt(f.covariance[8]);
    } else {
      options.sigma_table.apply(s);
    }
    if (!admitRtkSample(s, out.rtk)) continue;
    out.rtk.samples.push_back(s);
  }
  std::sort(out.rtk.samples.begin(), out.rtk.samples.end(),
            [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  out.rtk.samples.erase(std::unique(out.rtk.samples.begin(), out.rtk.samples.end(),
                                    [](const auto& a, const auto& b) { return a.t_s == b.t_s; }),
                        out.rtk.samples.end());
  warnRtkDrops(path, out.rtk);
  if (!out.rtk.samples.empty() && !out.rtk.samples.front().sigma_reported)
    out.rtk.warnings.push_back(path +
                               ": NavSatFix carries no covariance, sigma from the fix-type table");
  return out;
}

}  // namespace umf::io
