#pragma once
// A little-endian byte encoding of plain values for the workflow's cache files (keyframes,
// loops): exact (doubles as their bits), compact, and read back with every count checked
// against the bytes left, so a truncated or foreign file is an error, never a crash or a
// gigabyte allocation.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace umf {

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    bytes_.append(p, sizeof(T));
  }
  template <class T>
  void putVector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<uint64_t>(values.size());
    if (!values.empty())
      bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  /// `n` values of a plain type from `data` (e.g. the floats of n Eigen::Vector3f), after n.
  template <class T>
  void putArray(const T* data, size_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<uint64_t>(n);
    if (n) bytes_.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  void putString(const std::string& text) {
    put<uint64_t>(text.size());
    bytes_ += text;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Reads what ByteWriter wrote. After the first failed read every read fails and ok() is
/// false: check once at the end (or at a loop's head) instead of after every value.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (!take(sizeof(T))) return false;
    std::memcpy(&value, bytes_.data() + at_ - sizeof(T), sizeof(T));
    return true;
  }
  template <class T>
  bool getVector(std::vector<T>& values) {
    uint64_t n = 0;
    if (!get(n) || n > left() / sizeof(T)) return ok_ = false;
    values.resize(size_t(n));
    if (n == 0) return true;
    std::memcpy(values.data(), bytes_.data() + at_, size_t(n) * sizeof(T));
    at_ += size_t(n) * sizeof(T);
    return true;
  }
  /// What putArray wrote, into `data` of room for `n` values, which must be the count stored.
  template <class T>
  bool getArray(T* data, size_t n) {
    uint64_t stored = 0;
    if (!get(stored) || stored != n || n > left() / sizeof(T)) return ok_ = false;
    if (n) std::memcpy(data, bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return true;
  }
  /// The count putArray stored, without consuming it, checked against the bytes left.
  bool peekCount(uint64_t& n, size_t item_bytes) {
    if (!ok_ || left() < sizeof(uint64_t)) return ok_ = false;
    std::memcpy(&n, bytes_.data() + at_, sizeof(uint64_t));
    if (n > (left() - sizeof(uint64_t)) / std::max<size_t>(1, item_bytes)) return ok_ = false;
    return true;
  }
  bool getString(std::string& text) {
    uint64_t n = 0;
    if (!get(n) || n > left()) return ok_ = false;
    text.assign(bytes_, at_, size_t(n));
    at_ += size_t(n);
    return true;
  }
  /// A count of items that take at least `min_item_bytes` each: refused when the bytes left
  /// cannot hold that many.
  bool getCount(uint64_t& n, size_t min_item_bytes) {
    if (!get(n) || n > left() / std::max<size_t>(1, min_item_bytes)) return ok_ = false;
    return true;
  }
  bool ok() const { return ok_; }
  bool atEnd() const { return ok_ && at_ == bytes_.size(); }
  size_t left() const { return bytes_.size() - at_; }

 private:
  bool take(size_t n) {
    if (!ok_ || n > left()) return ok_ = false;
    at_ += n;
    return true;
  }
  const std::string& bytes_;
  size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace umf
