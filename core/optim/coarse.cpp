#include <ceres/product_manifold.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "optim/factors.h"
#include "optim/pose_graph.h"

namespace umf::optim {

bool Problem::has_rtk() const {
  for (const auto& t : tracks)
    if (!t.rtk.empty()) return true;
  return false;
}

Eigen::MatrixXd regularisedInformation(const Eigen::MatrixXd& information) {
  const Eigen::MatrixXd sym = 0.5 * (information + information.transpose());
  const double floor = 1e-6 * std::max(1e-12, sym.diagonal().maxCoeff());
  return sym + floor * Eigen::MatrixXd::Identity(sym.rows(), sym.cols());
}

std::optional<Eigen::Vector3d> translationSigmas(const Matrix6d& information) {
  if (!(information.diagonal().maxCoeff() > 0.0)) return std::nullopt;  // never measured
  const Matrix6d covariance = Matrix6d(regularisedInformation(information)).inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance.topLeftCorner<3, 3>());
  return solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

namespace detail {

PoseBlock toBlock(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {
      q.x(), q.y(), q.z(), q.w(), T.translation().x(), T.translation().y(), T.translation().z()};
}

Eigen::Isometry3d fromBlock(const PoseBlock& b) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(b[3], b[0], b[1], b[2]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(b[4], b[5], b[6]);
  return T;
}

Eigen::MatrixXd sqrtInformation(const Eigen::MatrixXd& information) {
  Eigen::LLT<Eigen::MatrixXd> llt(regularisedInformation(information));
  return llt.matrixU();
}

namespace {

// Information of one odometry step from keyframe a, twist [translation; rotation] in a's
// body frame. The rotation model is set in the world frame (tilt about east / north, yaw
// about up) and turned into a's frame: Σ_a = R_wᵀ Σ_w R_w with R_w a's orientation in W.
Eigen::Matrix<double, 6, 6> odometryInformation(const Eigen::Isometry3d& step,
                                                const Eigen::Matrix3d& R_world_a,
                                                const OdometryNoise& n) {
  const double d = step.translation().norm();
  const double st = n.sigma_t0_m + n.sigma_t_per_m * d;
  const double yaw = n.sigma_r0_rad + n.sigma_r_per_m * d;
  const double tilt = n.gravity_aligned ? std::min(n.sigma_tilt_rad, yaw) : yaw;
  const Eigen::Vector3d rotation_information_world(1 / (tilt * tilt), 1 / (tilt * tilt),
                                                   1 / (yaw * yaw));
  Eigen::Matrix<double, 6, 6> info = Eigen::Matrix<double, 6, 6>::Zero();
  info.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() / (st * st);
  info.bottomRightCorner<3, 3>() =
      R_world_a.transpose() * rotation_information_world.asDiagonal() * R_world_a;
  return info;
}

ceres::CostFunction* relativeCost(const Eigen::Isometry3d& T_ab,
                                  const Eigen::Matrix<double, 6, 6>& info) {
  auto* f = new RelativePoseCost{Eigen::Quaterniond(T_ab.linear()), T_ab.translation(),
                                 sqrtInformation(info)};
  return new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 7, 7>(f);
}

}  // namespace

// Per RTK observation of the track: how many observations of its kind (wandering or not)
// lie within its correlation window (see CoarseConfig::rtk_fixed_correlation_s).
std::vector<double> rtkCorrelationCounts(const Track& track, const CoarseConfig& c) {
  const Trajectory& odom = *track.odometry;
  std::vector<double> counts(track.rtk.size(), 1.0);
  for (bool wandering : {false, true}) {
    std::vector<size_t> of_kind;
    for (size_t i = 0; i < track.rtk.size(); ++i)
      if (track.rtk[i].wandering == wandering) of_kind.push_back(i);
    const double half = 0.5 * (wandering ? c.rtk_wander_correlation_s : c.rtk_fixed_correlation_s);
    auto time = [&](size_t i) { return odom[track.rtk[of_kind[i]].scan].t_s; };
    size_t lo = 0, hi = 0;  // [lo, hi): the window around observation j
    for (size_t j = 0; j < of_kind.size(); ++j) {
      while (time(lo) < time(j) - half) ++lo;
      while (hi < of_kind.size() && time(hi) <= time(j) + half) ++hi;
      counts[of_kind[j]] = double(hi - lo);
    }
  }
  return counts;
}

namespace {

// Where the track's clock correction is estimated: RTK in the graph, an offset with a σ.
bool estimatesClock(const Track& track, const CoarseConfig& c) {
  return c.use_rtk && c.estimate_clock_correction && track.clock_sigma_s > 0.0 &&
         !track.rtk.empty();
}

void addClockCorrections(ceres::Problem& problem, const Problem& in, const CoarseConfig& c,
                         Parameters& x, TypedBlocks& blocks) {
  x.clock.clear(), x.clock_estimated.clear();
  for (const auto& track : in.tracks) {
    x.clock.push_back(track.clock_correction_s);
    x.clock_estimated.push_back(estimatesClock(track, c));
  }
  for (size_t t = 0; t < in.tracks.size(); ++t) {
    problem.AddParameterBlock(&x.clock[t], 1);
    if (!x.clock_estimated[t]) {
      problem.SetParameterBlockConstant(&x.clock[t]);
      continue;
    }
    const double sigma = std::max(c.min_clock_sigma_s, in.tracks[t].clock_sigma_s);
    blocks["clock"].push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ClockPriorCost, 1, 1>(new ClockPriorCost{1.0 / sigma}),
        nullptr, &x.clock[t]));
    problem.SetParameterLowerBound(&x.clock[t], 0, -c.max_clock_correction_s);
    problem.SetParameterUpperBound(&x.clock[t], 0, c.max_clock_correction_s);
  }
}

void addRtk(ceres::Problem& problem, const Track& track, const CoarseConfig& c, bool estimated,
            std::vector<PoseBlock>& poses, double* correction, TypedBlocks& blocks) {
  const Trajectory& odom = *track.odometry;
  size_t k = 0;
  const std::vector<double> counts = rtkCorrelationCounts(track, c);
  for (size_t i = 0; i < track.rtk.size(); ++i) {
    const RtkObservation& obs = track.rtk[i];
    while (k + 1 < track.keyframe_scans.size() && track.keyframe_scans[k + 1] <= obs.scan) ++k;
    const Eigen::Isometry3d T_k_s =
        odom[track.keyframe_scans[k]].T_world_body.inverse() * odom[obs.scan].T_world_body;
    Eigen::Matrix3d covariance = obs.covariance;
    if (estimated)  // the correction's prior carries the offset's σ once, not per scan
      covariance.diagonal() =
          (covariance.diagonal() - obs.timing_variance).cwiseMax(0.05 * covariance.diagonal());
    auto* f = new RtkCost{T_k_s * c.lever_arm, obs.mean, obs.velocity,
                          sqrtInformation((counts[i] * covariance).inverse())};
    blocks["rtk"].push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RtkCost, 3, 7, 1>(f), new ceres::HuberLoss(c.rtk_huber),
        poses[track.keyframes[k]].data(), correction));
  }
}

}  // namespace

void addPosesOdometryRtk(ceres::Problem& problem, const Problem& in,
                         const std::vector<Eigen::Isometry3d>& initial, const CoarseConfig& c,
                         Parameters& x, TypedBlocks& blocks) {
  auto& poses = x.poses;
  poses.clear();
  for (const auto& T : initial) poses.push_back(toBlock(T));
  for (auto& p : poses)
    problem.AddParameterBlock(
        p.data(), 7,
        new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>());
  addClockCorrections(problem, in, c, x, blocks);
  for (size_t t = 0; t < in.tracks.size(); ++t) {
    const Track& track = in.tracks[t];
    const Trajectory& odom = *track.odometry;
    for (size_t k = 0; k + 1 < track.keyframes.size(); ++k) {
      const Eigen::Isometry3d step = odom[track.keyframe_scans[k]].T_world_body.inverse() *
                                     odom[track.keyframe_scans[k + 1]].T_world_body;
      const Eigen::Matrix3d R_world_a = initial[track.keyframes[k]].linear();
      blocks["odometry"].push_back(problem.AddResidualBlock(
          relativeCost(step, odometryInformation(step, R_world_a, c.odometry)), nullptr,
          poses[track.keyframes[k]].data(), poses[track.keyframes[k + 1]].data()));
    }
    if (c.odometry.gravity_aligned)
      for (size_t k = 0; k < track.keyframes.size(); ++k) {
        const Eigen::Vector3d up_in_body =
            odom[track.keyframe_scans[k]].T_world_body.linear().transpose() *
            Eigen::Vector3d::UnitZ();
        blocks["gravity"].push_back(problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<GravityCost, 3, 7>(
                new GravityCost{up_in_body, 1.0 / c.odometry.sigma_gravity_rad}),
            nullptr, poses[track.keyframes[k]].data()));
      }
    if (c.use_rtk) addRtk(problem, track, c, x.clock_estimated[t], poses, &x.clock[t], blocks);
  }
  bool any_fixed = false;
  for (const auto& track : in.tracks)
    if (track.fixed)
      for (size_t k : track.keyframes)
        problem.SetParameterBlockConstant(poses[k].data()), any_fixed = true;
  // Gauge: without RTK (or a fixed session) the first keyframe of the root is held constant.
  if ((!c.use_rtk || !in.has_rtk()) && !any_fixed && !poses.empty())
    problem.SetParameterBlockConstant(poses[0].data());
}

void addLoops(ceres::Problem& problem, const Problem& in, const CoarseConfig& c, Parameters& x,
              TypedBlocks& blocks) {
  auto& poses = x.poses;
  for (const auto& loop : in.loops)
    blocks["loop"].push_back(problem.AddResidualBlock(
        relativeCost(loop.T_a_b, c.loop_information_scale * loop.information),
        c.loop_cauchy > 0 ? new ceres::CauchyLoss(c.loop_cauchy) : nullptr, poses[loop.a].data(),
        poses[loop.b].data()));
}

void evaluateTypes(ceres::Problem& problem, const TypedBlocks& blocks,
                   std::vector<FactorStatistics>& stats, bool after) {
  for (const auto& [type, ids] : blocks) {
    ceres::Problem::EvaluateOptions options;
    options.residual_blocks = ids;
    double cost = 0.0;
    std::vector<double> residuals;
    problem.Evaluate(options, &cost, &residuals, nullptr, nullptr);
    double sum = 0.0;
    for (double r : residuals) sum += r * r;
    const double rms = residuals.empty() ? 0.0 : std::sqrt(sum / double(residuals.size()));
    auto it = std::find_if(stats.begin(), stats.end(), [&](auto& s) { return s.type == type; });
    if (it == stats.end()) it = stats.insert(stats.end(), FactorStatistics{type, ids.size()});
    (after ? it->cost_after : it->cost_before) = cost;
    (after ? it->rms_after : it->rms_before) = rms;
  }
}

namespace {
class ProgressCallback : public ceres::IterationCallback {
 public:
  ProgressCallback(ProgressSink& progress, int max_iterations, std::string message)
      : progress_(progress), max_(max_iterations), message_(std::move(message)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    progress_.report(std::min(1.0, double(s.iteration) / max_),
                     message_ + ", cost " + std::to_string(s.cost));
    return progress_.cancelled() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }

 private:
  ProgressSink& progress_;
  int max_;
  std::string message_;
};
}  // namespace

void solveInto(ceres::Problem& problem, const TypedBlocks& blocks, const Parameters& x,
               int max_iterations, ProgressSink& progress, const std::string& message,
               std::chrono::steady_clock::time_point started, StepResult& out) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.max_num_iterations = max_iterations;
  options.num_threads = 2;
  options.logging_type = ceres::SILENT;
  ProgressCallback callback(progress, max_iterations, message);
  options.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (summary.termination_type == ceres::USER_FAILURE || progress.cancelled()) {
    out.cancelled = true;
    out.message = "cancelled; the previous poses are kept";
    return;
  }
  evaluateTypes(problem, blocks, out.factors, true);
  out.cost_after = summary.final_cost;
  out.iterations = int(summary.iterations.size());
  for (size_t i = 0; i < x.poses.size(); ++i) out.keyframe_poses[i] = fromBlock(x.poses[i]);
  out.clock_corrections_s = x.clock;
  out.clock_estimated = x.clock_estimated;
  out.ok = summary.IsSolutionUsable();
  out.message = summary.BriefReport();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

}  // namespace detail

namespace {

StepResult solveCoarse(const Problem& in, const CoarseConfig& c, ProgressSink& progress,
                       std::chrono::steady_clock::time_point t0) {
  using namespace detail;
  StepResult out;
  out.keyframe_poses = in.keyframe_poses;
  if (in.keyframe_poses.empty()) {
    out.message = "no keyframes";
    return out;
  }
  ceres::Problem problem;
  Parameters x;
  TypedBlocks blocks;
  addPosesOdometryRtk(problem, in, in.keyframe_poses, c, x, blocks);
  addLoops(problem, in, c, x, blocks);
  evaluateTypes(problem, blocks, out.factors, false);
  problem.Evaluate({}, &out.cost_before, nullptr, nullptr, nullptr);
  solveInto(problem, blocks, x, c.max_iterations, progress, "coarse pose graph", t0, out);
  return out;
}

// The tracks whose estimated correction is too small to be told from the graph's own bias.
std::vector<size_t> insignificantCorrections(const Problem& in, const StepResult& step,
                                             const CoarseConfig& c) {
  std::vector<size_t> tracks;
  for (size_t t = 0; t < in.tracks.size() && t < step.clock_estimated.size(); ++t)
    if (step.clock_estimated[t] &&
        std::abs(step.clock_corrections_s[t] - in.tracks[t].clock_correction_s) <
            c.min_clock_correction_s)
      tracks.push_back(t);
  return tracks;
}

}  // namespace

StepResult optimizeCoarse(const Problem& in, const CoarseConfig& c, ProgressSink& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  StepResult out = solveCoarse(in, c, progress, t0);
  if (!out.ok || out.cancelled) return out;
  const std::vector<size_t> held = insignificantCorrections(in, out, c);
  if (held.empty()) return out;
  // Solved again from the same start with those offsets held, their RTK factors weighted as
  // if no correction had been estimated: the result is the one without the estimate.
  Problem again = in;
  for (size_t t : held) again.tracks[t].clock_sigma_s = 0.0;
  return solveCoarse(again, c, progress, t0);
}

void applyClockCorrections(const StepResult& step, Problem& problem) {
  if (!step.ok) return;
  for (size_t t = 0; t < problem.tracks.size() && t < step.clock_corrections_s.size(); ++t)
    if (step.clock_estimated[t]) problem.tracks[t].clock_correction_s = step.clock_corrections_s[t];
}

Trajectory correctedScanPoses(const Track& track, const std::vector<Eigen::Isometry3d>& kf_poses) {
  const Trajectory& odom = *track.odometry;
  Trajectory out = odom;
  if (track.keyframes.empty()) return out;
  // A scan between keyframes k and k+1 is placed from both through the odometry, and the two
  // placements are blended by time: continuous at the keyframes, exact at them.
  auto fromKeyframe = [&](size_t k, size_t s) {
    return kf_poses[track.keyframes[k]] *
           (odom[track.keyframe_scans[k]].T_world_body.inverse() * odom[s].T_world_body);
  };
  size_t k = 0;
  for (size_t s = 0; s < odom.size(); ++s) {
    while (k + 1 < track.keyframe_scans.size() && track.keyframe_scans[k + 1] <= s) ++k;
    Eigen::Isometry3d T = fromKeyframe(k, s);
    if (k + 1 < track.keyframe_scans.size() && s > track.keyframe_scans[k]) {
      const Eigen::Isometry3d U = fromKeyframe(k + 1, s);
      const double t0 = odom[track.keyframe_scans[k]].t_s,
                   t1 = odom[track.keyframe_scans[k + 1]].t_s;
      const double f = (odom[s].t_s - t0) / std::max(1e-9, t1 - t0);
      const Eigen::Quaterniond q0(T.linear()), q1(U.linear());
      T.linear() = q0.slerp(f, q1).toRotationMatrix();
      T.translation() = (1 - f) * T.translation() + f * U.translation();
    }
    out[s].T_world_body = T;
  }
  return out;
}

}  // namespace umf::optim
