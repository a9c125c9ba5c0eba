#include "common/error.h"

namespace umf {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::FileNotFound:
      return "file not found";
    case ErrorCode::CannotOpen:
      return "cannot open";
    case ErrorCode::BadHeader:
      return "bad header";
    case ErrorCode::Truncated:
      return "truncated data";
    case ErrorCode::NonFinite:
      return "non-finite value";
    case ErrorCode::NonUnitQuaternion:
      return "non-unit quaternion";
    case ErrorCode::NonIncreasingTime:
      return "non-increasing timestamps";
    case ErrorCode::ScanPoseMismatch:
      return "scan/pose mismatch";
    case ErrorCode::BadChecksum:
      return "bad checksum";
    case ErrorCode::BadValue:
      return "bad value";
    case ErrorCode::NoRtkFix:
      return "no RTK fix";
    case ErrorCode::UnsupportedVersion:
      return "unsupported version";
    case ErrorCode::WriteFailed:
      return "write failed";
    case ErrorCode::Cancelled:
      return "cancelled";
    case ErrorCode::InvalidArgument:
      return "invalid argument";
  }
  return "error";
}

std::string Error::describe() const {
  std::string out = path;
  if (line >= 0) out.append(":").append(std::to_string(line));
  if (byte_offset >= 0) {
    if (!out.empty()) out.append(": ");
    out.append("byte ").append(std::to_string(byte_offset));
  }
  if (!out.empty()) out.append(": ");
  out.append(message);
  return out;
}

}  // namespace umf
