#pragma once
// Point-to-plane ICP between two submaps (Gauss-Newton on SE(3), left perturbation), the
// verification step of every loop. The 6×6 information matrix comes from the ICP Hessian at
// the solution, scaled by the inlier residual variance; it is what weights the loop later.
//
// Twist order everywhere in the engine: [translation; rotation], matching the residual layout
// of the pose-graph factors.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "common/matrix6.h"

namespace umf::place {

using umf::Matrix6d;

struct IcpConfig {
  int max_iterations = 24;
  double max_distance_start_m = 3.0;  ///< correspondence gate, shrinks to the end value
  double max_distance_end_m = 1.0;
  double normal_voxel_m = 2.0;  ///< target normals: one plane fit per voxel
  int normal_min_points = 6;
  double normal_max_curvature = 0.05;  ///< λ0 / (λ0 + λ1 + λ2) of a usable target normal
  int max_source_points = 2000;        ///< the source is thinned evenly to this many points
  double min_fitness = 0.3;            ///< share of source points with a correspondence
  /// Point-to-plane RMSE of the inliers, m: between true loops' and ICP-converged false ones'
  /// (docs/benchmarks.md, "Why the defaults").
  double max_rmse_m = 0.15;
  double sigma_floor_m = 0.05;  ///< lower bound of the residual σ in the information
  double convergence_m = 1e-4;
};

struct IcpResult {
  bool accepted = false;
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  double fitness = 0.0, rmse_m = 0.0;
  /// The target's own roughness (IcpTarget::roughness), m.
  double target_roughness_m = 0.0;
  int iterations = 0;
  size_t inliers = 0;
  /// Information of a right perturbation of T_target_source, twist [translation; rotation].
  Matrix6d information = Matrix6d::Zero();
};

/// A target cloud with its k-d tree and normals, reusable for several sources.
class IcpTarget {
 public:
  IcpTarget(const std::vector<Eigen::Vector3f>& points, const IcpConfig& config = {});
  ~IcpTarget();
  IcpTarget(IcpTarget&&) noexcept;
  IcpTarget& operator=(IcpTarget&&) noexcept;
  size_t size() const;
  /// RMS distance of the target's points to the plane of their own normal voxel, over the
  /// voxels planar enough to give a normal, m: the point-to-plane RMSE that a perfect
  /// alignment of a second scan of the same surface cannot go below.
  double roughness() const;
  /// Nearest target point with a usable normal; false when none within `max_distance_m`.
  bool nearest(const Eigen::Vector3f& p, float max_distance_m, Eigen::Vector3f& point,
               Eigen::Vector3f& normal) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

IcpResult icpPointToPlane(const std::vector<Eigen::Vector3f>& source, const IcpTarget& target,
                          const Eigen::Isometry3d& guess, const IcpConfig& config = {});

/// Adjoint of T for twists ordered [translation; rotation]: exp(ξ) T = T exp(Ad(T⁻¹) ξ).
Matrix6d adjoint(const Eigen::Isometry3d& T);

/// Information of a right perturbation of A·X·B given the information of X's right
/// perturbation (A, B fixed rigid transforms).
Matrix6d informationOfProduct(const Matrix6d& information_X, const Eigen::Isometry3d& B);

}  // namespace umf::place
