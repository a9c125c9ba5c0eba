#pragma once
// Internal to core/optim: Ceres cost functors and the problem assembly shared by the coarse
// and fine stages. Included by optim/*.cpp only (Ceres headers stay out of public headers).
#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "optim/pose_graph.h"

namespace umf::optim::detail {

using PoseBlock = std::array<double, 7>;  ///< qx qy qz qw tx ty tz

/// Relative pose factor (odometry, loops), residual [translation; 2·vec(δq)] whitened.
struct RelativePoseCost {
  Eigen::Quaterniond q_ab;
  Eigen::Vector3d p_ab;
  Eigen::Matrix<double, 6, 6> sqrt_information;

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qa(a), qb(b);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(a + 4), pb(b + 4);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_ab_est = qa_inv * qb;
    const Eigen::Matrix<T, 3, 1> p_ab_est = qa_inv * (pb - pa);
    const Eigen::Quaternion<T> dq = q_ab.template cast<T>() * q_ab_est.conjugate();
    Eigen::Matrix<T, 6, 1> r;
    r.template head<3>() = p_ab_est - p_ab.template cast<T>();
    r.template tail<3>() = T(2.0) * dq.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = sqrt_information.template cast<T>() * r;
    return true;
  }
};

/// Gravity factor: the keyframe's up axis seen in its body frame against the one the
/// IMU-aided odometry reports (its frame is gravity-aligned, as W is). Residual 3-vector,
/// whitened by 1/σ; its component along the up axis is second order, so in effect two.
struct GravityCost {
  Eigen::Vector3d up_in_body;  ///< R_odom_bodyᵀ · e_z
  double inverse_sigma;

  template <typename T>
  bool operator()(const T* k, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(k);
    const Eigen::Matrix<T, 3, 1> up = q.conjugate() * Eigen::Matrix<T, 3, 1>(T(0), T(0), T(1));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(residual);
    out = T(inverse_sigma) * (up - up_in_body.template cast<T>());
    return true;
  }
};

/// RTK position factor: the antenna of a scan, placed from its keyframe through the odometry
/// in between (T_k_s) and the lever arm, against the GP mean moved by the session's clock
/// correction δ (a block of its own, constant when not estimated): mean − δ·v.
struct RtkCost {
  Eigen::Vector3d antenna_in_keyframe;  ///< T_k_s · lever arm
  Eigen::Vector3d mean;
  Eigen::Vector3d velocity;
  Eigen::Matrix3d sqrt_information;

  template <typename T>
  bool operator()(const T* k, const T* correction, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(k);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(k + 4);
    const Eigen::Matrix<T, 3, 1> antenna = q * antenna_in_keyframe.template cast<T>() + p;
    const Eigen::Matrix<T, 3, 1> moved =
        mean.template cast<T>() - correction[0] * velocity.template cast<T>();
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(residual);
    out = sqrt_information.template cast<T>() * (antenna - moved);
    return true;
  }
};

/// Zero-mean prior on a session's clock correction, whitened by its σ.
struct ClockPriorCost {
  double inverse_sigma;
  template <typename T>
  bool operator()(const T* correction, T* residual) const {
    residual[0] = T(inverse_sigma) * correction[0];
    return true;
  }
};

PoseBlock toBlock(const Eigen::Isometry3d& T);
Eigen::Isometry3d fromBlock(const PoseBlock& b);
/// Upper-triangular S with SᵀS = information (regularised when nearly singular).
Eigen::MatrixXd sqrtInformation(const Eigen::MatrixXd& information);

/// Residual blocks by factor type, for the per-type statistics.
using TypedBlocks = std::map<std::string, std::vector<ceres::ResidualBlockId>>;

/// The parameters of a graph: a pose block per keyframe, a clock correction per track.
struct Parameters {
  std::vector<PoseBlock> poses;
  std::vector<double> clock;
  std::vector<bool> clock_estimated;
};

/// Adds the pose blocks (product manifold), odometry and RTK factors, the clock corrections
/// (with their priors where estimated) and the gauge.
void addPosesOdometryRtk(ceres::Problem& problem, const Problem& in,
                         const std::vector<Eigen::Isometry3d>& initial, const CoarseConfig& config,
                         Parameters& parameters, TypedBlocks& blocks);
void addLoops(ceres::Problem& problem, const Problem& in, const CoarseConfig& config,
              Parameters& parameters, TypedBlocks& blocks);

/// Cost and whitened RMS of each factor type at the current parameter values.
void evaluateTypes(ceres::Problem& problem, const TypedBlocks& blocks,
                   std::vector<FactorStatistics>& stats, bool after);

/// Runs the solver with progress and cancellation and fills `out`: on cancel the poses it
/// already holds are kept and `cancelled` is set; else the after-statistics, costs, solved
/// poses and clock corrections and the time since `started`.
void solveInto(ceres::Problem& problem, const TypedBlocks& blocks, const Parameters& parameters,
               int max_iterations, ProgressSink& progress, const std::string& message,
               std::chrono::steady_clock::time_point started, StepResult& out);

}  // namespace umf::optim::detail
