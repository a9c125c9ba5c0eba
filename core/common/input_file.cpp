#include "common/input_file.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace umf {

Expected<uint64_t> checkInputFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || status.type() == fs::file_type::not_found)
    return fail(ErrorCode::FileNotFound, "no such file", path);
  switch (status.type()) {
    case fs::file_type::regular:
      break;
    case fs::file_type::directory:
      return fail(ErrorCode::CannotOpen, "is a folder, not a file", path);
    case fs::file_type::fifo:
      return fail(ErrorCode::CannotOpen, "is a FIFO (named pipe), not a regular file", path);
    case fs::file_type::block:
    case fs::file_type::character:
      return fail(ErrorCode::CannotOpen, "is a device, not a regular file", path);
    default:
      return fail(ErrorCode::CannotOpen, "is not a regular file", path);
  }
  const uint64_t size = fs::file_size(path, ec);
  if (ec) return fail(ErrorCode::CannotOpen, "cannot read its size: " + ec.message(), path);
  return size;
}

Expected<std::string> readWholeFile(const std::string& path, uint64_t max_bytes) {
  auto size = checkInputFile(path);
  if (!size) return tl::unexpected(size.error());
  if (*size > max_bytes)
    return fail(ErrorCode::BadValue,
                "is " + std::to_string(*size) + " bytes, over the " + std::to_string(max_bytes) +
                    " this file may have",
                path);
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  std::string bytes(size_t(*size), '\0');
  if (!bytes.empty() && !in.read(bytes.data(), std::streamsize(bytes.size())))
    return fail(ErrorCode::CannotOpen, "could not be read to its end", path);
  return bytes;
}

bool LineReader::next(std::string& line) {
  line.clear();
  std::streambuf* buffer = in_.rdbuf();
  if (!buffer || too_long_) return false;
  bool any = false;
  for (;;) {
    const int c = buffer->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in_.setstate(std::ios::eofbit);
      break;
    }
    any = true;
    ++bytes_consumed_;
    if (c == '\n') break;
    if (line.size() >= max_bytes_) {
      too_long_ = true;
      ++line_number_;
      return false;
    }
    line.push_back(char(c));
  }
  if (!any) return false;
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

Error LineReader::tooLongError(const std::string& path) const {
  return Error{ErrorCode::BadValue,
               "line longer than " + std::to_string(max_bytes_) + " bytes (not a text file?)", path,
               line_number_, -1};
}

bool parseFiniteDouble(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(value);
}

bool parseInteger(const std::string& text, int64_t min, int64_t max, int64_t& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long parsed = std::strtoll(text.c_str(), &end, 10);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE) return false;
  if (parsed < min || parsed > max) return false;
  value = parsed;
  return true;
}

}  // namespace umf
