#include "place/voxel_grid.h"

#include <unordered_map>

namespace umf::place {

struct VoxelAccumulator::Impl {
  float voxel_m;
  std::unordered_map<VoxelKey, uint32_t> slot;  // voxel -> index into sums
  std::vector<Eigen::Vector3d> sums;
  std::vector<uint32_t> counts;
};

VoxelAccumulator::VoxelAccumulator(float voxel_m) : impl_(new Impl{voxel_m, {}, {}, {}}) {}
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
  const auto [it, inserted] = impl_->slot.try_emplace(voxelKey(voxelIndex(p, impl_->voxel_m)),
                                                      uint32_t(impl_->sums.size()));
  if (inserted) impl_->sums.emplace_back(Eigen::Vector3d::Zero()), impl_->counts.push_back(0);
  impl_->sums[it->second] += p.cast<double>();
  ++impl_->counts[it->second];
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
