#pragma once
// Guards for every file the engine reads: only regular files are opened, and text is read in
// lines of bounded length, so a FIFO, a device or a 5 GB file without a newline cannot hang the
// reader or exhaust memory.
#include <cstdint>
#include <istream>
#include <string>

#include "common/error.h"

namespace umf {

/// Longest text line any reader accepts (NMEA, CSV, TUM and PCD headers are far shorter).
constexpr size_t kMaxLineBytes = 64 * 1024;

/// The file's size, or an error naming why it cannot be read: missing, a folder, a FIFO, a
/// device or socket, or unreadable.
Expected<uint64_t> checkInputFile(const std::string& path);

/// The whole file's bytes (a regular file of at most `max_bytes`), or an error naming why not.
Expected<std::string> readWholeFile(const std::string& path, uint64_t max_bytes);

/// Reads '\n'-terminated lines (a trailing '\r' removed) of at most kMaxLineBytes.
class LineReader {
 public:
  explicit LineReader(std::istream& in, size_t max_bytes = kMaxLineBytes)
      : in_(in), max_bytes_(max_bytes) {}
  /// False at the end of the input or when a line is longer than the limit (see tooLong()).
  bool next(std::string& line);
  int64_t lineNumber() const { return line_number_; }
  /// Bytes taken from the stream so far (lines and their terminators).
  uint64_t bytesConsumed() const { return bytes_consumed_; }
  bool tooLong() const { return too_long_; }
  /// The error for a line over the limit, naming the file and line.
  Error tooLongError(const std::string& path) const;

 private:
  std::istream& in_;
  size_t max_bytes_;
  int64_t line_number_ = 0;
  uint64_t bytes_consumed_ = 0;
  bool too_long_ = false;
};

/// Parses the whole text as a finite double ("1e400", "nan", "12abc" are refused).
bool parseFiniteDouble(const std::string& text, double& value);
/// Parses the whole text as a decimal integer in [min, max].
bool parseInteger(const std::string& text, int64_t min, int64_t max, int64_t& value);

}  // namespace umf
