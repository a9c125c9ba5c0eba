#pragma once
// The RTK spatiotemporal alignment stage for one session: DTW clock offset on the
// motion-excitation windows (optionally refined to sub-sample precision), the local GP's
// RTK mean and covariance at every scan time, and the rigid RTK-to-scene transform.
//
// Sign convention (the report's and truth.json's): t_rtk + offset = t_odometry. DTW pairs
// odometry sample i with RTK sample j at the same instant, so offset = mean(t_odom_i − t_rtk_j)
// over the warping path, and the RTK time of a scan is t_scan − offset. (The paper writes
// Δt = mean(t_r − t_s) and then t_aligned = t_r + Δt, which moves RTK time the wrong way.)
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/pose.h"
#include "common/progress.h"
#include "common/rigid_align.h"
#include "io/geo.h"
#include "io/rtk.h"
#include "rtk/clock_search.h"
#include "rtk/dtw.h"
#include "rtk/local_gp.h"
#include "rtk/motion_window.h"

namespace umf::rtk {

struct TimeAlignmentConfig {
  MotionWindowConfig window;  ///< start-up window for the refinement and the SVD
  /// DTW uses the first seconds of motion only: displacement magnitudes carry the odometry's
  /// scale error, which biases the offset by scale × time since the start.
  double dtw_window_s = 8.0;
  DtwConfig dtw;
  GpConfig gp;
  bool estimate_offset = true;          ///< false: RTK used with its raw timestamps …
  double nominal_offset_s = 0.0;        ///< … plus this known offset (GPS−UTC leap seconds)
  double nominal_offset_sigma_s = 0.0;  ///< σ of that given offset (0: exact)
  bool refine = true;                   ///< sub-sample refinement of the DTW offset
  double refine_half_range_s = 0.12;
  double refine_window_s = 8.0;  ///< seconds of motion the refinement compares
  double hover_lead_s = 3.0;     ///< samples before the motion start in the refinement / SVD
  /// The estimated offset's own uncertainty, carried into every prediction as σ_Δt² v vᵀ
  /// (diagonal part; v the GP mean's velocity): at 10 m/s a 2 ms clock error moves the RTK
  /// position 2 cm along the track, as much as a fixed solution's own noise. The defaults are
  /// near the measured RMS of each estimator's errors (docs/benchmarks.md, "Why the defaults").
  double refined_offset_sigma_s = 0.002;
  double dtw_offset_sigma_s = 0.010;
  AlignMode align_mode = AlignMode::Auto;
  /// The whole-flight search beside the start-up DTW: candidates, excitation windows, the
  /// offset's σ from their spread, and the self-check that makes a session suspect.
  ClockSearchConfig clock;
  bool operator==(const TimeAlignmentConfig&) const = default;
};

struct SessionRtkInput {
  std::string name;
  Trajectory poses;                ///< scan poses in the root (scene) frame, odometry clock
  std::vector<io::RtkSample> rtk;  ///< GNSS clock
};

struct SessionRtkResult {
  bool ok = false;
  std::string message;                                                ///< why it failed, or notes
  double offset_dtw_s = 0.0, offset_refined_s = 0.0, offset_s = 0.0;  ///< offset_s: used
  MotionWindow odometry_window, rtk_window;
  DtwResult dtw;
  GpFit gp;
  std::vector<GpPrediction> predictions;  ///< per scan, ENU, at t_scan − offset
  Eigen::Isometry3d T_root_enu = Eigen::Isometry3d::Identity();
  bool yaw_only = false;
  std::vector<Eigen::Vector3d> mean_root;  ///< per scan, RTK mean in the root frame
  std::vector<Eigen::Matrix3d> cov_root;   ///< per scan, RTK covariance in the root frame
  double residual_rmse_m = 0.0, residual_max_m = 0.0, residual_fixed_rmse_m = 0.0;
  size_t samples_used = 0, pairs_used = 0;
  double offset_sigma_s = 0.0;  ///< σ_Δt carried into the predictions
  ClockEvidence clock;
  RtkSelfCheck check;
  /// Still suspect after the wide search: its RTK stays out of the georeference and the
  /// coarse graph (loops attach the session to the others) unless the user forces it in.
  bool rejected = false;
  bool forced = false;  ///< the user kept a rejected session's RTK (set by the pipeline)
  /// Its σ_Δt or σ_Δt × speed over the configured limits (set by the pipeline, which flags it
  /// clock_offset_uncertain): the coarse graph then corrects the offset with the poses.
  bool offset_uncertain = false;
  /// Whether the georeference and the factor graphs may use this session's RTK.
  bool usable() const { return ok && (!rejected || forced); }
};

/// The RTK's velocity at each prediction: central differences of the neighbouring
/// predictions' means (predictions ordered by time; zero where a neighbour is not valid).
std::vector<Eigen::Vector3d> predictionVelocities(const std::vector<GpPrediction>& predictions);

/// Adds σ_Δt² v_a² per axis to each prediction's variance, v from predictionVelocities.
void addTimingVariance(std::vector<GpPrediction>& predictions, double sigma_s);

/// The GP configuration for a receiver's log: a query counts as in a gap when it is farther
/// than 1.5 median sample intervals from both neighbours, bounded to [0.75 intervals,
/// config.max_gap_s] (0.075 s at 20 Hz, 0.3 s at 5 Hz, 0.75 s at 1 Hz).
GpConfig gpConfigFor(const GpConfig& config, const std::vector<io::RtkSample>& rtk);

/// The q-quantile (0–1) of the speed between consecutive poses, 0 for fewer than two poses: an
/// offset error δ moves the RTK by δ times this along the track.
double speedQuantile(const Trajectory& poses, double q);

/// σ_Δt from the configuration alone (the floor of the result's offset_sigma_s): refined,
/// DTW-only, or 0 when the offset was given, not estimated.
double offsetSigma(const TimeAlignmentConfig& config);

/// A result computed on the session's poses in one frame, expressed for the same poses moved
/// rigidly by T_new_old: the clock offset and GP do not depend on the frame, and the rigid fit
/// is equivariant, so only the transform and the per-scan means / covariances change.
SessionRtkResult reframeRtk(const SessionRtkResult& result, const Eigen::Isometry3d& T_new_old);

SessionRtkResult alignSessionRtk(const SessionRtkInput& input, const io::EnuFrame& project_frame,
                                 const TimeAlignmentConfig& config = {},
                                 ProgressSink& progress = nullProgress());

}  // namespace umf::rtk
