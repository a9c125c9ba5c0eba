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

/// A grid's voxels sorted by key: each one's sums, and its place in the grid's insertion order.
/// The voxels end with one more, a sentinel (key ~0, above every voxel key; zero sums), so that
/// a merge reads past a part's last voxel without a test. One array of whole voxels: a merge
/// reads each part as one stream.
struct SortedVoxels {
  struct Voxel {
    VoxelKey key = ~VoxelKey(0);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint32_t count = 0;
    uint32_t order = 0;  ///< index in the grid's insertion order
  };
  std::vector<Voxel> voxels{Voxel{}};
  size_t size() const { return voxels.size() - 1; }
};

/// The permutation that sorts `keys` ascending, stable (LSD radix sort; digits that all keys
/// share are skipped, so keys from a small region sort in a few passes).
std::vector<uint32_t> sortedOrder(const std::vector<uint64_t>& keys);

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
  size_t voxels() const;
  /// Empties it, keeping its table's room: the keyframe pass refills one grid per segment.
  void clear();
  /// Centroids in insertion order of their voxels (deterministic for a given input order),
  /// less `origin`.
  std::vector<Eigen::Vector3f> centroids(
      const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) const;
  SortedVoxels sorted() const;

 private:
  struct Impl;
  Impl* impl_;
};

/// What `centroids(origin)` gives on an empty grid into which the grids of `parts` have been
/// merged in turn, to the bit and in the same order, by merging sorted runs: no hash lookups
/// in a table larger than the cache. The keyframe pass builds each submap so from the
/// segments of scans it holds.
std::vector<Eigen::Vector3f> mergedCentroids(const std::vector<const SortedVoxels*>& parts,
                                             const Eigen::Vector3d& origin);

/// Centroid of each occupied voxel.
std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             float voxel_m);

}  // namespace umf::place
