#include "place/icp.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "place/point_tree.h"
#include "place/voxel_grid.h"
#include "place/voxel_table.h"

namespace umf::place {

struct IcpTarget::Impl {
  std::vector<Eigen::Vector3f> points;
  // Our own exact k-d tree, not PCL's FLANN one: FLANN enters an OpenMP region on every
  // query, and its spinning worker threads took as much CPU as the searches themselves.
  PointTree tree;
  std::vector<Eigen::Vector3f> normals;  // NaN where the neighbourhood is not planar
  double roughness_m = 0.0;
};

IcpTarget::IcpTarget(const std::vector<Eigen::Vector3f>& points, const IcpConfig& c)
    : impl_(std::make_unique<Impl>()) {
  impl_->points = points;
  impl_->normals.assign(points.size(), Eigen::Vector3f::Constant(NAN));
  if (points.size() < 5) return;
  impl_->tree = PointTree(points);
  // Normals from the covariance of each normal voxel (linear time, unlike a k-NN per point):
  // the points of a voxel share its plane when the voxel is planar enough.
  struct Moments {
    int n = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  };
  const float voxel = float(c.normal_voxel_m);
  struct VoxelNormal {
    Moments moments;
    Eigen::Vector3f normal = Eigen::Vector3f::Constant(NAN);
  };
  VoxelTable<VoxelNormal> voxels;
  long planar_points = 0;
  double planar_spread = 0.0;  // Σ n·λ0: squared distances of the points to their voxel plane
  std::vector<VoxelKey> key_of(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    key_of[i] = voxelKey(voxelIndex(points[i], voxel));
    auto& m = voxels[key_of[i]].moments;
    const Eigen::Vector3d p = points[i].cast<double>();
    ++m.n, m.sum += p, m.outer += p * p.transpose();
  }
  for (auto& v : voxels.values()) {
    const Moments& m = v.moments;
    if (m.n < c.normal_min_points) continue;
    const Eigen::Vector3d mean = m.sum / m.n;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.outer / m.n - mean * mean.transpose());
    const double total = eig.eigenvalues().sum();
    if (total <= 0.0 || eig.eigenvalues()(0) / total > c.normal_max_curvature) continue;
    v.normal = eig.eigenvectors().col(0).cast<float>();
    planar_points += m.n;
    planar_spread += m.n * std::max(0.0, eig.eigenvalues()(0));
  }
  impl_->roughness_m = planar_points ? std::sqrt(planar_spread / double(planar_points)) : 0.0;
  for (size_t i = 0; i < points.size(); ++i) impl_->normals[i] = voxels.find(key_of[i])->normal;
}

IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;
size_t IcpTarget::size() const {
  return impl_->points.size();
}
double IcpTarget::roughness() const {
  return impl_->roughness_m;
}

bool IcpTarget::nearest(const Eigen::Vector3f& p, float max_distance_m, Eigen::Vector3f& point,
                        Eigen::Vector3f& normal) const {
  if (impl_->points.size() < 5) return false;
  float d2 = 0.0f;
  const int index = impl_->tree.nearest(p, max_distance_m * max_distance_m, d2);
  if (index < 0) return false;
  normal = impl_->normals[size_t(index)];
  if (!std::isfinite(normal.x())) return false;
  point = impl_->points[size_t(index)];
  return true;
}

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Isometry3d expTwist(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.tail<3>();
  if (w.norm() > 1e-12) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  T.translation() = xi.head<3>();
  return T;
}

struct Linearisation {
  Matrix6d H = Matrix6d::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  double sum_r2 = 0.0;
  size_t inliers = 0;
};

// Point-to-plane normal equations for T (left perturbation in the target frame).
Linearisation linearise(const std::vector<Eigen::Vector3f>& source, const IcpTarget& target,
                        const Eigen::Isometry3d& T, float max_distance) {
  Linearisation lin;
  Eigen::Vector3f q, n;
  for (const auto& p : source) {
    const Eigen::Vector3d pt = T * p.cast<double>();
    if (!target.nearest(pt.cast<float>(), max_distance, q, n)) continue;
    const Eigen::Vector3d nd = n.cast<double>();
    const double r = nd.dot(pt - q.cast<double>());
    // Huber weight at 0.2 m: trees and edges give large point-to-plane residuals.
    const double w = std::abs(r) < 0.2 ? 1.0 : 0.2 / std::abs(r);
    Eigen::Matrix<double, 6, 1> J;
    J << nd, pt.cross(nd);
    lin.H += w * J * J.transpose();
    lin.g += w * J * r;
    lin.sum_r2 += r * r;
    ++lin.inliers;
  }
  return lin;
}

}  // namespace

Matrix6d adjoint(const Eigen::Isometry3d& T) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = skew(T.translation()) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

Matrix6d informationOfProduct(const Matrix6d& information_X, const Eigen::Isometry3d& B) {
  // (X exp(η)) B = X B exp(Ad(B⁻¹) η): the product's twist is Ad(B⁻¹) η.
  const Matrix6d A_inv = adjoint(B);  // (Ad(B⁻¹))⁻¹ = Ad(B)
  return A_inv.transpose() * information_X * A_inv;
}

IcpResult icpPointToPlane(const std::vector<Eigen::Vector3f>& source_all, const IcpTarget& target,
                          const Eigen::Isometry3d& guess, const IcpConfig& c) {
  IcpResult out;
  out.T_target_source = guess;
  out.target_roughness_m = target.roughness();
  if (source_all.empty() || target.size() < 5) return out;
  std::vector<Eigen::Vector3f> source;
  const size_t step = std::max<size_t>(1, source_all.size() / size_t(c.max_source_points));
  for (size_t i = 0; i < source_all.size(); i += step) source.push_back(source_all[i]);

  Eigen::Isometry3d T = guess;
  const int schedule = std::max(1, c.max_iterations / 2);
  for (int it = 0; it < c.max_iterations; ++it) {
    const double f = std::min(1.0, double(it) / schedule);
    const float gate =
        float(c.max_distance_start_m + f * (c.max_distance_end_m - c.max_distance_start_m));
    const auto lin = linearise(source, target, T, gate);
    out.iterations = it + 1;
    if (lin.inliers < 30) break;
    const Eigen::Matrix<double, 6, 1> dx =
        -(lin.H + 1e-6 * Matrix6d::Identity()).ldlt().solve(lin.g);
    T = expTwist(dx) * T;
    if (f >= 1.0 && dx.norm() < c.convergence_m) break;
  }
  const auto final_lin = linearise(source, target, T, float(c.max_distance_end_m));
  out.T_target_source = T;
  out.inliers = final_lin.inliers;
  out.fitness = double(final_lin.inliers) / double(source.size());
  out.rmse_m = final_lin.inliers ? std::sqrt(final_lin.sum_r2 / double(final_lin.inliers)) : 1e9;
  const double sigma = std::max(c.sigma_floor_m, out.rmse_m);
  // H was built for a left perturbation in the target frame: exp(ξ) T = T exp(Ad(T⁻¹) ξ), so
  // the right twist η = Ad(T⁻¹) ξ has information Ad(T)ᵀ H Ad(T).
  const Matrix6d A = adjoint(T);
  out.information = A.transpose() * (final_lin.H / (sigma * sigma)) * A;
  out.accepted = out.fitness >= c.min_fitness && out.rmse_m <= c.max_rmse_m;
  return out;
}

}  // namespace umf::place
