#pragma once
// Expected failures in core are values, never exceptions or prints: an Error names the file,
// the line (or byte offset) and what is wrong, so the GUI and CLI can show it as it is.
#include <cstdint>
#include <string>
#include <tl/expected.hpp>

namespace umf {

enum class ErrorCode {
  FileNotFound,
  CannotOpen,
  BadHeader,
  Truncated,
  NonFinite,
  NonUnitQuaternion,
  NonIncreasingTime,
  ScanPoseMismatch,
  BadChecksum,
  BadValue,
  NoRtkFix,
  UnsupportedVersion,
  WriteFailed,
  Cancelled,
  InvalidArgument,
};

const char* toString(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::InvalidArgument;
  std::string message;       ///< what is wrong, in plain words
  std::string path;          ///< the file or folder concerned, may be empty
  int64_t line = -1;         ///< 1-based line, or -1 when not applicable
  int64_t byte_offset = -1;  ///< byte offset in binary files, or -1

  /// "path:line: message" (or "path: byte N: message"), the one-line form shown to users.
  std::string describe() const;
};

template <class T>
using Expected = tl::expected<T, Error>;

inline tl::unexpected<Error> fail(ErrorCode code, std::string message, std::string path = {},
                                  int64_t line = -1, int64_t byte_offset = -1) {
  return tl::unexpected<Error>(Error{code, std::move(message), std::move(path), line, byte_offset});
}

}  // namespace umf
