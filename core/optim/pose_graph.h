#pragma once
// The factor graphs of the coarse and fine stages, over the keyframes of one scene graph, in a
// world frame W: the project ENU frame when the scene has RTK, else the root session's odometry
// frame. Plain data in and out; Ceres stays inside the .cpp files.
//
// Uncertainty models (each factor weighted by its own):
// - odometry between consecutive keyframes: the front end gives no covariance, so
//   σ_t = σ_t0 + k_t·d and, about gravity, σ_yaw = σ_r0 + k_r·d for a step of d metres (drift
//   grows with travel); roll and pitch a constant σ_tilt (an IMU-aided front end sees gravity),
//   and a gravity factor per keyframe holds its up axis to the odometry's within σ_gravity;
// - loops: the ICP information matrix, scaled by `loop_information_scale` (the Hessian counts
//   every ICP point as independent, which residuals correlated along a surface are not), with
//   a Cauchy loss;
// - RTK: the MOGP predictive covariance at the scan time (already in W), Huber loss, one factor
//   per scan, attached to the keyframe before it through the odometry in between; the
//   covariance multiplied by the number of factors sharing one correlated receiver error
//   (CoarseConfig::rtk_wander_correlation_s), so a float episode weighs as the few independent
//   measurements it holds, not as hundreds; where the RTK stage's clock offset is uncertain,
//   a per-session correction δ of it is estimated with the poses (the mean moved by −δ·v,
//   the offset's σ then carried once by δ's prior instead of by every factor);
// - planes (fine): σ_k = sqrt(mean over the frame's planar points of h(π)²), h(π) = sqrt(λ3) of
//   the plane cluster; the frame factor counted once per plane cluster the frame touches
//   (FineConfig::per_cluster).
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "common/matrix6.h"
#include "common/pose.h"
#include "common/progress.h"

namespace umf::optim {

struct RtkObservation {
  size_t scan = 0;                                 ///< pose index in the session
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< antenna position in W
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  /// Float, single or DGNSS solution: its error wanders over seconds instead of being white.
  bool wandering = false;
  /// The RTK's velocity in W at the scan: a clock-offset error δ moves the mean by δ·v.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  /// The part of `covariance` that is the clock offset's own σ_Δt² v vᵀ (per axis). When the
  /// graph estimates the offset's correction, the factor leaves it out: the correction's prior
  /// carries it once for the whole session instead of once per scan.
  Eigen::Vector3d timing_variance = Eigen::Vector3d::Zero();
  /// The mean where a clock correction δ (s, added to the RTK stage's offset) puts it.
  Eigen::Vector3d meanAt(double correction_s) const { return mean - correction_s * velocity; }
};

struct Track {  ///< one session of the scene
  int session = 0;
  const Trajectory* odometry = nullptr;  ///< scan poses in the session's odometry frame
  std::vector<size_t> keyframe_scans;    ///< scan index of each of its keyframes
  std::vector<size_t> keyframes;         ///< problem-wide keyframe index of each
  std::vector<RtkObservation> rtk;
  bool fixed = false;  ///< the user holds this session: its keyframe poses stay constant
  /// The RTK stage's clock-offset σ: when > 0 (and CoarseConfig::estimate_clock_correction),
  /// the coarse graph estimates a correction to that offset, with a zero-mean prior of this σ.
  double clock_sigma_s = 0.0;
  /// The correction applied to the RTK means (the coarse graph's, for the fine stage).
  double clock_correction_s = 0.0;
};

struct LoopConstraint {
  size_t a = 0, b = 0;  ///< problem-wide keyframe indices
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
  Matrix6d information = Matrix6d::Identity();  ///< [translation; rotation]
};

struct FramePoints {  ///< the fine stage's frame: a keyframe's submap (not copied)
  const std::vector<Eigen::Vector3f>* points = nullptr;
  Eigen::Isometry3f T_body_cloud = Eigen::Isometry3f::Identity();  ///< cloud frame -> body
};

struct Problem {
  std::vector<Track> tracks;
  std::vector<LoopConstraint> loops;
  std::vector<Eigen::Isometry3d> keyframe_poses;  ///< initial T_W_body per keyframe
  std::vector<FramePoints> frames;                ///< per keyframe (fine stage only)
  bool has_rtk() const;
};

struct OdometryNoise {
  double sigma_t0_m = 0.02, sigma_t_per_m = 0.004;
  /// Rotation about gravity (yaw), which LIO cannot observe and which drifts with travel.
  double sigma_r0_rad = 3e-4, sigma_r_per_m = 1e-4;
  /// Roll and pitch between two keyframes. An IMU-aided front end (FAST-LIO / FAST-LIVO2)
  /// observes gravity, so its tilt error stays bounded instead of growing with distance;
  /// without this, RTK position noise leaks into the keyframes' tilt (tenths of a degree),
  /// which at 100 m range moves points by decimetres. A front end without an IMU
  /// should set it to the yaw model: `gravity_aligned = false`.
  bool gravity_aligned = true;
  double sigma_tilt_rad = 2e-4;
  /// The same front end's absolute roll / pitch error against gravity (FAST-LIO class:
  /// 0.05–0.1°). With it each keyframe keeps the odometry's up axis: RTK positions cannot see
  /// a tilt of the body, and a vertical velocity bias of the odometry would otherwise be
  /// explained as one.
  double sigma_gravity_rad = 1e-3;
};

struct CoarseConfig {
  OdometryNoise odometry;
  double loop_information_scale = 0.02;
  double loop_cauchy = 1.0;  ///< in whitened units; 0: no robust loss
  bool use_rtk = true;
  double rtk_huber = 3.0;  ///< in whitened units (3σ)
  /// How long the receiver error stays correlated. One RTK factor per scan would count the
  /// same error many times over (10 scans a second against a float solution that wanders for
  /// seconds), so each factor's covariance is multiplied by the number of the session's
  /// factors of its kind within this window around it: the factors of one window then weigh
  /// as one measurement. Fixed: one receiver epoch (5 Hz); float / single: the seconds-long
  /// wander of an unresolved solution (the simulator's Gauss-Markov τ = 5 s).
  double rtk_fixed_correlation_s = 0.2;
  double rtk_wander_correlation_s = 5.0;
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Zero();  ///< antenna in the body frame
  int max_iterations = 50;
  /// Estimate each session's clock-offset correction with the poses. The RTK stage fits the
  /// offset against the raw odometry, whose drift biases it (tens of ms); in the graph the
  /// loops and the odometry's local shape hold the poses, and a wrong offset shows as the RTK
  /// displaced along the track, opposite ways on opposite strips.
  bool estimate_clock_correction = true;
  double min_clock_sigma_s = 0.005;      ///< floor of the correction's prior σ
  double max_clock_correction_s = 0.25;  ///< bound: δ·v must stay a small, linear shift
  /// A smaller correction is within the graph's own bias (the odometry's shape moves δ by
  /// 1–8 ms on offsets that were right, measured on the presets): such a session keeps the
  /// RTK stage's offset and the graph is solved again with it held.
  double min_clock_correction_s = 0.005;
};

struct FactorStatistics {
  std::string type;  ///< "odometry", "gravity", "loop", "rtk", "plane"
  size_t count = 0;
  double cost_before = 0.0, cost_after = 0.0;
  double rms_before = 0.0, rms_after = 0.0;  ///< whitened residual RMS
};

struct StepResult {
  bool ok = false, cancelled = false;
  std::string message;
  std::vector<Eigen::Isometry3d> keyframe_poses;  ///< T_W_body after the step
  std::vector<FactorStatistics> factors;
  /// Per track: the clock correction after the step (s) and whether it was estimated.
  std::vector<double> clock_corrections_s;
  std::vector<bool> clock_estimated;
  double cost_before = 0.0, cost_after = 0.0, seconds = 0.0;
  int iterations = 0;
  // Fine stage only.
  size_t planes = 0, plane_points = 0;
  double mean_thickness_m = 0.0;  ///< mean sqrt(λ3) of the plane clusters
};

/// The coarse pose graph: odometry, loops, RTK. Gauge: the RTK factors when the scene has
/// RTK, else the first keyframe held constant. On cancel the input poses are returned.
StepResult optimizeCoarse(const Problem& problem, const CoarseConfig& config,
                          ProgressSink& progress = nullProgress());

/// Writes a solve's clock corrections into the problem's tracks (where it estimated them), so
/// that later solves and checks of the problem place the RTK where the solve did.
void applyClockCorrections(const StepResult& step, Problem& problem);

/// A relative factor's information as the graphs use it: made symmetric and, where nearly
/// singular (a flat-ground ICP leaves directions unconstrained), positive definite with a small
/// floor (1e-6 of its largest diagonal) that keeps the factor solvable without inventing
/// information.
Eigen::MatrixXd regularisedInformation(const Eigen::MatrixXd& information);

/// The standard deviations of a relative pose's translation along its best, middle and worst
/// constrained directions (ascending), from its [translation; rotation] information as the
/// graphs regularise it: the rotation marginalised out, so a flat-ground loop shows its
/// horizontal slack however its frame is turned. Empty for a loop without an information
/// matrix (never measured by ICP).
std::optional<Eigen::Vector3d> translationSigmas(const Matrix6d& information);

/// Scan poses in W: each keyframe's correction (new pose · old odometry pose⁻¹) interpolated
/// between keyframes in time and applied to the odometry.
Trajectory correctedScanPoses(const Track& track,
                              const std::vector<Eigen::Isometry3d>& keyframe_poses);

}  // namespace umf::optim
