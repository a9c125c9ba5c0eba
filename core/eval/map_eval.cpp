#include "eval/map_eval.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unordered_map>

#include "place/voxel_grid.h"

namespace umf::eval {
namespace {

struct Gaussian {
  double n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean() const { return sum / n; }
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d mu = mean();
    return (outer - n * mu * mu.transpose()) / std::max(1.0, n - 1.0);
  }
};

std::unordered_map<place::VoxelKey, Gaussian> voxelGaussians(
    const std::vector<Eigen::Vector3f>& pts, float voxel) {
  std::unordered_map<place::VoxelKey, Gaussian> out;
  for (const auto& p : pts) {
    auto& g = out[place::voxelKey(place::voxelIndex(p, voxel))];
    const Eigen::Vector3d d = p.cast<double>();
    g.n += 1, g.sum += d, g.outer += d * d.transpose();
  }
  return out;
}

Eigen::Matrix3d sqrtSpd(const Eigen::Matrix3d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (m + m.transpose()));
  const Eigen::Vector3d s = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * s.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

double wasserstein2(const Eigen::Vector3d& mu1, const Eigen::Matrix3d& s1,
                    const Eigen::Vector3d& mu2, const Eigen::Matrix3d& s2) {
  const Eigen::Matrix3d r2 = sqrtSpd(s2);
  const Eigen::Matrix3d cross = sqrtSpd(r2 * s1 * r2);
  const double w2 = (mu1 - mu2).squaredNorm() + (s1 + s2 - 2.0 * cross).trace();
  return std::sqrt(std::max(0.0, w2));
}

MapEvalResult evaluateMap(const std::vector<Eigen::Vector3f>& estimate,
                          const std::vector<Eigen::Vector3f>& reference, const MapEvalConfig& c) {
  MapEvalResult out;
  const float voxel = float(c.voxel_m);
  const auto est = voxelGaussians(estimate, voxel);
  const auto ref = voxelGaussians(reference, voxel);
  std::unordered_map<place::VoxelKey, double> w;
  std::vector<std::pair<Eigen::Vector3i, double>> compared;
  double sum = 0.0;
  for (const auto& [key, ge] : est) {
    if (ge.n < c.min_points) continue;
    const auto it = ref.find(key);
    if (it == ref.end() || it->second.n < c.min_points) continue;
    const double d =
        wasserstein2(ge.mean(), ge.covariance(), it->second.mean(), it->second.covariance());
    w[key] = d;
    compared.push_back({place::voxelIndex(ge.mean().cast<float>(), voxel), d});
    sum += d;
  }
  out.voxels_compared = compared.size();
  if (compared.empty()) return out;
  out.awd_m = sum / double(compared.size());
  // The voxel index of a voxel's mean is its own index (the mean lies inside the voxel).
  double scs_sum = 0.0;
  size_t scs_n = 0;
  const int r = c.neighbourhood;
  for (const auto& [index, d] : compared) {
    double s = 0.0, s2 = 0.0;
    int n = 0;
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy)
        for (int dz = -r; dz <= r; ++dz) {
          if (!dx && !dy && !dz) continue;
          const auto it = w.find(place::voxelKey(index + Eigen::Vector3i(dx, dy, dz)));
          if (it == w.end()) continue;
          s += it->second, s2 += it->second * it->second, ++n;
        }
    if (n < 2) continue;
    const double mean = s / n, var = std::max(0.0, s2 / n - mean * mean);
    if (mean > 0) scs_sum += std::sqrt(var) / mean, ++scs_n;
  }
  out.scs = scs_n ? scs_sum / double(scs_n) : 0.0;
  return out;
}

}  // namespace umf::eval
