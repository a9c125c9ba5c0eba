#include "common/rigid_align.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace umf {

RigidAlignment rigidAlign(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& dst, AlignMode mode) {
  RigidAlignment out;
  const size_t n = std::min(src.size(), dst.size());
  if (n < 3) return out;
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) mu_s += src[i] / double(n), mu_d += dst[i] / double(n);
  Eigen::Matrix3d cov_s = Eigen::Matrix3d::Zero(), H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    cov_s += (src[i] - mu_s) * (src[i] - mu_s).transpose();
    H += (src[i] - mu_s) * (dst[i] - mu_d).transpose();
  }
  const Eigen::Vector3d spread = Eigen::JacobiSVD<Eigen::Matrix3d>(cov_s).singularValues();
  out.yaw_only = mode == AlignMode::YawOnly ||
                 (mode == AlignMode::Auto && std::sqrt(spread[1]) < 0.02 * std::sqrt(spread[0]));
  Eigen::Matrix3d R;
  if (out.yaw_only) {
    // Best rotation about z: θ = atan2(Σ (s × d)_z, Σ s·d) over the horizontal components.
    double sin_sum = 0.0, cos_sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d s = (src[i] - mu_s).head<2>(), d = (dst[i] - mu_d).head<2>();
      sin_sum += s.x() * d.y() - s.y() * d.x();
      cos_sum += s.dot(d);
    }
    R = Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
  } else {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    R = svd.matrixV() * D * svd.matrixU().transpose();
  }
  out.T_dst_src.linear() = R;
  out.T_dst_src.translation() = mu_d - R * mu_s;
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double e = (out.T_dst_src * src[i] - dst[i]).norm();
    out.residuals_m.push_back(e);
    sum += e * e;
    out.max_m = std::max(out.max_m, e);
  }
  out.rmse_m = std::sqrt(sum / double(n));
  out.ok = true;
  return out;
}

std::vector<double> similarityResiduals(const std::vector<Eigen::Vector3d>& src,
                                        const std::vector<Eigen::Vector3d>& dst) {
  const size_t n = std::min(src.size(), dst.size());
  if (n < 3) return {};
  Eigen::Vector3d mu_s = Eigen::Vector3d::Zero(), mu_d = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) mu_s += src[i] / double(n), mu_d += dst[i] / double(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double var_s = 0.0;
  for (size_t i = 0; i < n; ++i) {
    H += (dst[i] - mu_d) * (src[i] - mu_s).transpose() / double(n);
    var_s += (src[i] - mu_s).squaredNorm() / double(n);
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  // The scale absorbs the odometry's scale error (0.2 % on the presets), no more: a free scale
  // collapses to zero where the RTK stands still, fitting any moving odometry to its noise.
  const double free_scale =
      var_s > 0 ? (svd.singularValues().asDiagonal() * D).trace() / var_s : 1.0;
  const double scale = std::clamp(free_scale, 0.95, 1.05);
  std::vector<double> residuals(n);
  for (size_t i = 0; i < n; ++i)
    residuals[i] = (scale * R * (src[i] - mu_s) + mu_d - dst[i]).norm();
  return residuals;
}

double similarityResidual(const std::vector<Eigen::Vector3d>& src,
                          const std::vector<Eigen::Vector3d>& dst) {
  const auto residuals = similarityResiduals(src, dst);
  if (residuals.empty()) return 1e9;
  double sum = 0.0;
  for (double e : residuals) sum += e * e;
  return std::sqrt(sum / double(residuals.size()));
}

}  // namespace umf
