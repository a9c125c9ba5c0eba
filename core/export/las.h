#pragma once
// LAS 1.4, point data record format 7 (16-bit RGB, GPS time), written streaming: points go to
// disk as they come, and the header (counts, bounds) is completed on close(). A reader for
// uncompressed LAS 1.2–1.4 (formats 0–10) is here too, for round trips and real data.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/error.h"

namespace umf {
class AtomicFile;
}

namespace umf::exporter {

struct LasPoint {
  Eigen::Vector3d xyz;  ///< in the file's CRS (UTM metres, or local ENU)
  uint16_t intensity = 0;
  uint16_t red = 0, green = 0, blue = 0;
  uint16_t source_id = 1;  ///< session id, >= 1
  /// Adjusted Standard GPS time (GPS seconds − 1e9), or GPS week time when the file says so
  double gps_time = 0.0;
  uint8_t classification = 0;
  bool overlap = false;
  float residual = 0.f;  ///< written only when the residual Extra Bytes field is on
};

struct LasOptions {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< the data minimum, for precision
  double scale = 0.001;                              ///< metres per integer step
  std::string wkt;                                   ///< OGC WKT of the CRS; empty: no CRS VLR
  uint16_t file_source_id = 0;                       ///< 0 for merged files
  std::string system_identifier = "MERGE";
  bool residual_extra_bytes = false;  ///< per-point float "residual" (metres)
  /// Global encoding bit 0: point times are Adjusted Standard GPS time; clear: GPS week time
  /// (seconds of the week, for RTK clocks whose week is not known).
  bool adjusted_standard_time = true;
};

/// Points encoded apart from the file (LasWriter::encodeChunk, any thread) and what the
/// header needs of them; LasWriter::append writes them in the file's order.
struct LasChunk {
  std::vector<uint8_t> bytes;
  uint64_t count = 0;
  Eigen::Vector3d min = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-INFINITY);
  /// A bad point stops the chunk: the bytes hold the points before it, this names it (its
  /// number counted from the chunk's first point, which append() makes the file's).
  std::optional<Error> error;
  uint64_t error_index = 0;
};

class LasWriter {
 public:
  static Expected<std::unique_ptr<LasWriter>> open(const std::string& path,
                                                   const LasOptions& options);
  ~LasWriter();
  Expected<void> write(const LasPoint& point);
  /// Points encoded into one buffer and written with one call; on a bad point, the points
  /// before it are written and the error names it.
  Expected<void> write(std::span<const LasPoint> points);
  /// The points' records, as write() would put them in the file; const, so scans can be
  /// encoded on several threads while one appends.
  LasChunk encodeChunk(std::span<const LasPoint> points) const;
  /// Writes an encoded chunk after the points so far (then its error, if it has one).
  Expected<void> append(const LasChunk& chunk);
  /// Writes the final header (counts, bounds from the quantised coordinates) and closes.
  Expected<void> close();
  uint64_t count() const { return count_; }
  /// True when `xyz` is finite and fits the int32 coordinates of this file's scale and offset.
  bool representable(const Eigen::Vector3d& xyz) const;
  bool adjustedStandardTime() const { return options_.adjusted_standard_time; }

 private:
  LasWriter() = default;
  Expected<void> writeHeader();
  /// Appends the point's record to the chunk; false (and the chunk's error) on a bad point.
  bool encode(const LasPoint& point, LasChunk& chunk) const;
  std::string path_;
  LasOptions options_;
  std::unique_ptr<AtomicFile> atomic_;  ///< the temporary, renamed over path_ by close()
  std::FILE* file_ = nullptr;
  uint32_t point_offset_ = 0, vlr_count_ = 0;
  uint16_t record_length_ = 36;
  uint64_t count_ = 0;
  uint64_t by_return_[15] = {};
  Eigen::Vector3d min_, max_;
};

/// Converts Unix UTC seconds to Adjusted Standard GPS time (leap seconds from io::toGpsTime).
double unixToAdjustedGps(double unix_seconds);

struct LasHeaderInfo {
  int version_major = 0, version_minor = 0;
  int point_format = 0, record_length = 0;
  uint16_t global_encoding = 0, file_source_id = 0;
  std::string system_identifier, generating_software;
  uint64_t point_count = 0;
  Eigen::Vector3d scale, offset, min, max;
  std::string wkt;  ///< from an OGC WKT VLR (2112), if any
};

struct LasData {
  LasHeaderInfo header;
  std::vector<LasPoint> points;
};

/// Reads an uncompressed LAS file (LAZ is refused with a clear message).
Expected<LasData> readLas(const std::string& path);

}  // namespace umf::exporter
