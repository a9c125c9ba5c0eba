#pragma once
// PLY, binary little endian: double x y z (full CRS coordinates, no offset needed), uchar
// red green blue, float intensity, and one float `scalar_<name>` per extra field (the naming
// CloudCompare uses). Streaming: the vertex count is patched into the header on close().
#include <Eigen/Core>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/error.h"

namespace umf {
class AtomicFile;
}

namespace umf::exporter {

struct PlyOptions {
  bool rgb = true;
  bool intensity = true;
  std::vector<std::string> scalar_names;  ///< written as scalar_<name>
};

struct PlyPoint {
  Eigen::Vector3d xyz;
  uint32_t rgb = 0;
  float intensity = 0.0f;
};

class PlyWriter {
 public:
  static Expected<std::unique_ptr<PlyWriter>> open(const std::string& path,
                                                   const PlyOptions& options);
  ~PlyWriter();
  /// `scalars` must hold one value per scalar name.
  Expected<void> write(const Eigen::Vector3d& xyz, uint32_t rgb, float intensity,
                       const std::vector<float>& scalars = {});
  /// Vertices without scalars (the file has none), encoded together and written with one call.
  Expected<void> write(std::span<const PlyPoint> points);
  Expected<void> close();
  uint64_t count() const { return count_; }

 private:
  PlyWriter() = default;
  std::string path_;
  PlyOptions options_;
  std::unique_ptr<AtomicFile> atomic_;  ///< the temporary, renamed over path_ by close()
  std::FILE* file_ = nullptr;
  long count_position_ = 0;
  uint64_t count_ = 0;
  std::vector<uint8_t> buffer_;
};

}  // namespace umf::exporter
