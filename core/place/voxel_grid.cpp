#include "place/voxel_grid.h"

#include <algorithm>
#include <utility>

namespace umf::place {
namespace {

// No key has its top bit set (three 21-bit fields), so it marks an empty slot.
constexpr VoxelKey kEmpty = ~VoxelKey(0);

// splitmix64's finaliser: neighbouring cells differ in a few low bits of each field, which an
// identity hash on a power-of-two table would pile into the same slots.
inline uint64_t mix(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

// Open addressing with linear probing: a submap adds ~10⁵–10⁶ points into ~10⁵ voxels, where a
// node-based map spends most of its time allocating and chasing pointers.
struct VoxelAccumulator::Impl {
  float voxel_m;
  std::vector<VoxelKey> keys;    // slot -> key, kEmpty when free
  std::vector<uint32_t> values;  // slot -> index into sums
  std::vector<Eigen::Vector3d> sums;
  std::vector<uint32_t> counts;
  VoxelKey last_key = kEmpty;  // consecutive points of a scan often share a voxel
  uint32_t last_index = 0;

  uint32_t indexOf(VoxelKey key) {
    if (key == last_key) return last_index;
    if (2 * (sums.size() + 1) > keys.size()) grow();
    const size_t mask = keys.size() - 1;
    size_t slot = mix(key) & mask;
    while (keys[slot] != kEmpty && keys[slot] != key) slot = (slot + 1) & mask;
    if (keys[slot] == kEmpty) {
      keys[slot] = key, values[slot] = uint32_t(sums.size());
      sums.emplace_back(Eigen::Vector3d::Zero()), counts.push_back(0);
    }
    last_key = key, last_index = values[slot];
    return last_index;
  }

  void grow() {
    std::vector<VoxelKey> old_keys(std::max<size_t>(1024, 2 * keys.size()), kEmpty);
    std::vector<uint32_t> old_values(old_keys.size());
    std::swap(old_keys, keys), std::swap(old_values, values);
    const size_t mask = keys.size() - 1;
    for (size_t i = 0; i < old_keys.size(); ++i) {
      if (old_keys[i] == kEmpty) continue;
      size_t slot = mix(old_keys[i]) & mask;
      while (keys[slot] != kEmpty) slot = (slot + 1) & mask;
      keys[slot] = old_keys[i], values[slot] = old_values[i];
    }
  }
};

VoxelAccumulator::VoxelAccumulator(float voxel_m) : impl_(new Impl{voxel_m, {}, {}, {}, {}}) {}
VoxelAccumulator::~VoxelAccumulator() {
  delete impl_;
}
VoxelAccumulator::VoxelAccumulator(VoxelAccumulator&& other) noexcept : impl_(other.impl_) {
  other.impl_ = nullptr;
}
VoxelAccumulator& VoxelAccumulator::operator=(VoxelAccumulator&& other) noexcept {
  std::swap(impl_, other.impl_);
  return *this;
}

void VoxelAccumulator::add(const Eigen::Vector3f& p) {
  const uint32_t i = impl_->indexOf(voxelKey(voxelIndex(p, impl_->voxel_m)));
  impl_->sums[i] += p.cast<double>();
  ++impl_->counts[i];
}

size_t VoxelAccumulator::voxels() const {
  return impl_->sums.size();
}

std::vector<Eigen::Vector3f> VoxelAccumulator::centroids() const {
  std::vector<Eigen::Vector3f> out(impl_->sums.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = (impl_->sums[i] / double(impl_->counts[i])).cast<float>();
  return out;
}

std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             float voxel_m) {
  VoxelAccumulator grid(voxel_m);
  for (const auto& p : points) grid.add(p);
  return grid.centroids();
}

}  // namespace umf::place
