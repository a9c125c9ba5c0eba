#include "place/voxel_grid.h"

#include <algorithm>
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

void VoxelAccumulator::merge(const VoxelAccumulator& other) {
  const auto& keys = other.impl_->voxels.keys();
  const auto& sums = other.impl_->voxels.values();
  impl_->voxels.reserve(impl_->voxels.size() + keys.size());  // at most that many
  impl_->voxels.updateEach(keys, [&](Impl::Sum& mine, size_t i) {
    mine.sum += sums[i].sum;
    mine.count += sums[i].count;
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

std::vector<Eigen::Vector3f> voxelDownsample(const std::vector<Eigen::Vector3f>& points,
                                             float voxel_m) {
  VoxelAccumulator grid(voxel_m);
  grid.add(points);
  return grid.centroids();
}

}  // namespace umf::place
