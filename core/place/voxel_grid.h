#pragma once
// Integer voxel keys and centroid downsampling, shared by submaps, descriptors and the plane
// map. Keys pack three signed 21-bit cell indices into 64 bits (±1 M cells per axis).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace umf::place {

using VoxelKey = uint64_t;

inline VoxelKey voxelKey(int x, int y, int z) {
  constexpr uint64_t mask = (uint64_t(1) << 21) - 1;
  return ((uint64_t(x) & mask) << 42) | ((uint64_t(y) & mask) << 21) | (uint64_t(z) & mask);
}

inline Eigen::Vector3i voxelIndex(const Eigen::Vector3f& p, float voxel_m) {
  return {int(std::floor(p.x() / voxel_m)), int(std::floor(p.y() / voxel_m)),
          int(std::floor(p.z() / voxel_m))};
}

inline VoxelKey voxelKey(const Eigen::Vector3i& i) {
  return voxelKey(i.x(), i.y(), i.z());
}

/// Accumulates points into voxels and returns one centroid per occupied voxel.
class VoxelAccumulator {
 public:
  explicit VoxelAccumulator(float voxel_m);
  ~VoxelAccumulator();
  VoxelAccumulator(VoxelAccumulator&&) noexcept;
  VoxelAccumulator& operator=(VoxelAccumulator&&) noexcept;

  void add(const Eigen::Vector3f& p);
  /// The same as adding each point in turn (the same sums to the bit), with the voxels of
  /// later points fetched from memory while earlier ones are summed.
  void add(const std::vector<Eigen::Vector3f>& points);
  /// Adds every voxel's sum and count of `other`, which must have the same voxel size: the
  /// result is that of adding other's points here (up to the sums' rounding).
  void merge(const VoxelAccumulator& other);
  size_t voxels() const;
  /// Empties it, keeping its table's room: the keyframe pass refills one grid per segment.
  void clear();
  /// Centroids in insertion order of their voxels (deterministic for a given input order),
  /// less `origin`.
  std::vector<Eigen::Vector3f> centroids(
      const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) const;

 private:
  struct Impl;
  Impl* impl_;
};

/// Centroid of each occupied voxel.
std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             float voxel_m);

}  // namespace umf::place
