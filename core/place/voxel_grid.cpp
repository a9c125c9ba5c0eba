#include "place/voxel_grid.h"

#include <algorithm>
#include <bit>
#include <utility>

#include "place/voxel_table.h"

namespace umf::place {

// The centroid sums of a submap's ~10⁵ voxels, in the open-addressing VoxelTable.
struct VoxelAccumulator::Impl {
  struct Sum {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint32_t count = 0;
  };
  float voxel_m;
  VoxelTable<Sum> voxels;
  VoxelKey last_key = ~VoxelKey(0);  // consecutive points of a scan often share a voxel
  Sum* last = nullptr;               // valid until the next insertion of a new voxel
  std::vector<VoxelKey> run_keys;    // add(points): the voxel of each run of points …
  std::vector<uint32_t> run_ends;    // … and where the run ends
};

VoxelAccumulator::VoxelAccumulator(float voxel_m)
    : impl_(new Impl{voxel_m, {}, ~VoxelKey(0), nullptr, {}, {}}) {}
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
  const VoxelKey key = voxelKey(voxelIndex(p, impl_->voxel_m));
  if (key != impl_->last_key) impl_->last = &impl_->voxels[key], impl_->last_key = key;
  impl_->last->sum += p.cast<double>();
  ++impl_->last->count;
}

void VoxelAccumulator::add(const std::vector<Eigen::Vector3f>& points) {
  // Consecutive points in one voxel form a run, looked up once, as add(p) does.
  auto& keys = impl_->run_keys;
  auto& ends = impl_->run_ends;
  keys.clear(), ends.clear();
  for (uint32_t i = 0; i < points.size(); ++i) {
    const VoxelKey key = voxelKey(voxelIndex(points[i], impl_->voxel_m));
    if (keys.empty() || key != keys.back()) {
      if (!keys.empty()) ends.push_back(i);
      keys.push_back(key);
    }
  }
  if (!keys.empty()) ends.push_back(uint32_t(points.size()));
  impl_->voxels.updateEach(keys, [&](Impl::Sum& voxel, size_t run) {
    for (uint32_t i = run ? ends[run - 1] : 0; i < ends[run]; ++i)
      voxel.sum += points[i].cast<double>();
    voxel.count += ends[run] - (run ? ends[run - 1] : 0);
  });
  impl_->last_key = ~VoxelKey(0), impl_->last = nullptr;  // the table may have moved
}

void VoxelAccumulator::clear() {
  impl_->voxels.clear();
  impl_->last_key = ~VoxelKey(0), impl_->last = nullptr;
}

size_t VoxelAccumulator::voxels() const {
  return impl_->voxels.size();
}

std::vector<Eigen::Vector3f> VoxelAccumulator::centroids(const Eigen::Vector3d& origin) const {
  const auto& sums = impl_->voxels.values();
  std::vector<Eigen::Vector3f> out(sums.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = (sums[i].sum / double(sums[i].count) - origin).cast<float>();
  return out;
}

std::vector<uint32_t> sortedOrder(const std::vector<uint64_t>& keys) {
  constexpr int kBits = 11, kDigits = 6;  // 66 bits
  constexpr size_t kBuckets = size_t(1) << kBits;
  const size_t n = keys.size();
  std::vector<uint32_t> order(n), next(n);
  for (uint32_t i = 0; i < n; ++i) order[i] = i;
  if (n < 2) return order;
  std::vector<uint32_t> counts(kDigits * kBuckets, 0);
  for (const uint64_t key : keys)
    for (int d = 0; d < kDigits; ++d)
      ++counts[size_t(d) * kBuckets + ((key >> (d * kBits)) & (kBuckets - 1))];
  for (int d = 0; d < kDigits; ++d) {
    uint32_t* count = &counts[size_t(d) * kBuckets];
    const uint64_t first_digit = (keys[0] >> (d * kBits)) & (kBuckets - 1);
    if (count[first_digit] == n) continue;  // every key has this digit
    uint32_t start = 0;
    for (size_t b = 0; b < kBuckets; ++b) {
      const uint32_t c = count[b];
      count[b] = start, start += c;
    }
    for (const uint32_t i : order) next[count[(keys[i] >> (d * kBits)) & (kBuckets - 1)]++] = i;
    order.swap(next);
  }
  return order;
}

SortedVoxels VoxelAccumulator::sorted() const {
  const auto& keys = impl_->voxels.keys();
  const auto& sums = impl_->voxels.values();
  const std::vector<uint32_t> order = sortedOrder(keys);
  SortedVoxels out;
  out.voxels.resize(keys.size() + 1);  // the last one stays the sentinel
  for (size_t i = 0; i < keys.size(); ++i) {
    const uint32_t v = order[i];
    out.voxels[i] = {keys[v], sums[v].sum, sums[v].count, v};
  }
  return out;
}

std::vector<Eigen::Vector3f> mergedCentroids(const std::vector<const SortedVoxels*>& parts,
                                             const Eigen::Vector3d& origin) {
  // One pass over all parts at once: the smallest key at the parts' heads is the next voxel,
  // summed over the parts holding it in their order, as merging them in turn sums it. Its
  // place in the merged grid's insertion order: the first part holding it, then its index in
  // that part's own order. A voxel is in 1.5 of about 8 parts on a survey, so the parts
  // holding it are found as a bit mask by comparisons without branches (which parts hold a
  // voxel follows no pattern a branch predictor could learn), and only those are read.
  constexpr VoxelKey kDone = ~VoxelKey(0);
  constexpr size_t kWord = 64;  // parts per mask
  const size_t m = parts.size();
  std::vector<uint32_t> head(m, 0);
  std::vector<VoxelKey> heads(m);
  size_t bound = 0;
  for (size_t p = 0; p < m; ++p) heads[p] = parts[p]->voxels[0].key, bound += parts[p]->size();
  // Kept per thread: a submap's merge fills megabytes, and fresh pages for each would cost
  // as much as the merge.
  struct Merged {
    Eigen::Vector3d sum;
    uint32_t count;
  };
  thread_local std::vector<Merged> merged;
  thread_local std::vector<uint64_t> rank;
  merged.clear(), rank.clear();
  merged.reserve(bound), rank.reserve(bound);
  while (m > 0) {
    VoxelKey key = heads[0];
    for (size_t p = 1; p < m; ++p) key = std::min(key, heads[p]);
    if (key == kDone) break;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    uint32_t count = 0;
    uint64_t first = kDone;
    for (size_t word = 0; word < m; word += kWord) {
      const size_t width = std::min(kWord, m - word);
      uint64_t holders = 0;
      for (size_t b = 0; b < width; ++b) holders |= uint64_t(heads[word + b] == key) << b;
      for (; holders; holders &= holders - 1) {
        const size_t p = word + size_t(std::countr_zero(holders));
        const SortedVoxels::Voxel* voxel = &parts[p]->voxels[head[p]++];
        sum += voxel->sum;
        count += voxel->count;
        if (first == kDone) first = uint64_t(p) << 32 | voxel->order;
        heads[p] = voxel[1].key;  // the sentinel after the last voxel
      }
    }
    merged.push_back({sum, count}), rank.push_back(first);
  }
  const auto order = sortedOrder(rank);
  std::vector<Eigen::Vector3f> out(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const Merged& voxel = merged[order[i]];
    out[i] = (voxel.sum / double(voxel.count) - origin).cast<float>();
  }
  return out;
}

std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             float voxel_m) {
  VoxelAccumulator grid(voxel_m);
  grid.add(points);
  return grid.centroids();
}

}  // namespace umf::place
