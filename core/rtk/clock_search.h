#pragma once
// The clock offset from the whole flight, beside the paper's start-up DTW: motion profiles of
// odometry and RTK (horizontal speed, vertical speed, lateral acceleration: all unchanged by
// the unknown yaw between the two frames) cross-correlated over a wide range of offsets, the
// excitation windows the flight offers (take-off, each turn's entry and exit, landing), and a
// score for any offset that odometry drift does not hide: the similarity fit of odometry onto
// RTK in consecutive short segments, whose median RMSE grows with the speed times the offset
// error wherever the flight turns or changes speed.
//
// Offsets follow time_alignment.h: t_rtk + offset = t_odometry.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rtk/motion_window.h"

namespace umf::rtk {

struct ClockSearchConfig {
  bool enabled = true;
  /// Coarse search around each centre (the nominal offset, and the offset that lines up the
  /// two logs' first samples): ±60 s of logging start difference plus GPS−UTC leap seconds.
  double half_range_s = 80.0;
  double wide_half_range_s = 400.0;   ///< the retry of a suspect session
  double grid_s = 0.1;                ///< resampling step of the motion profiles
  int max_peaks = 4;                  ///< correlation peaks kept as candidates
  double excitation_window_s = 10.0;  ///< length of one per-window offset estimate
  double min_jerk_mps2 = 0.3;         ///< change of acceleration over 1 s that makes a window
  int max_windows = 16;
  /// Segments of the score that picks and refines a candidate: long enough to hold a turn and
  /// the next strip flown the other way, where an offset cannot hide as a shift along the line.
  double segment_s = 60.0;
  /// Candidates are scored on RTK-fixed pairs alone when at least this fraction of the log
  /// (and 30 samples) is fixed: float epochs scatter by decimetres, and a wrong offset that
  /// maps the flight onto fewer of them would score better than the right one.
  double score_fixed_min_fraction = 0.25;
  /// Segments of the self-check: short, so that the odometry's drift stays under the RTK's σ.
  double check_segment_s = 10.0;
  /// A session is suspect when the local fit on RTK-fixed epochs misses by more than this many
  /// reported σ (and by more than the floor), or misses by that many σ while its window
  /// estimates disagree beyond the spread limit.
  double suspect_ratio = 5.0;
  double suspect_floor_m = 0.25;
  /// Above the floor a misfit is still the odometry's drift while shifting the offset by 0.2 s
  /// either way makes it this much worse (a sharp minimum at the offset); above the ceiling
  /// the RTK is suspect regardless.
  double min_sharpness = 1.3;
  double suspect_ceiling_m = 1.0;
  double max_spread_s = 0.15;
  /// The start-up estimate is kept while it is this close to the best candidate, or its score
  /// is within 10 % plus this of the best candidate's.
  double keep_startup_within_s = 0.25;
  double keep_startup_tolerance_m = 0.02;
  /// … but never when its score is worse than this many times the best candidate's (plus the
  /// tolerance): a start-up refined on a few samples of a 1 Hz receiver can sit 0.2 s off.
  double keep_startup_max_ratio = 2.0;
  /// The last refinement of whichever candidate won: the RTK-fixed scans of the whole flight
  /// in segments of `pooled_segment_s`, each fitted by a similarity plus a velocity-bias
  /// drift, and the offset within ±pooled_half_range_s minimising their pooled squared
  /// residuals. Its σ is the curvature's, widened for residuals that are correlated over
  /// `residual_correlation_s` (the odometry's drift and the GP's smoothing).
  bool pooled_refinement = true;
  double pooled_segment_s = 20.0;
  /// ±0.2 s: the candidate it starts from can be 0.1–0.2 s off where the odometry drifts fast.
  double pooled_half_range_s = 0.2;
  int pooled_drift_degree = 2;  ///< see driftFreeSquares
  /// A pooled fit over fewer segments does not replace a whole-flight or excitation-window
  /// estimate (their disagreement enters its σ): on the clock-offset corpora (seeds 2026, 4242
  /// and 2026 on true poses) the worst errors drop 148 → 76, 34 → 22 and 211 → 145 ms.
  int pooled_min_segments = 3;
  /// A kept start-up estimate gives way to the pooled fit when the two are farther apart than
  /// this: well beyond the scatter of either where both hold (docs/benchmarks.md).
  double startup_max_disagreement_s = 0.04;
  double residual_correlation_s = 5.0;
  /// A session whose offset σ exceeds this is flagged clock_offset_uncertain, and so is one
  /// whose σ times its flying speed (90th percentile) exceeds max_along_track_sigma_m.
  double max_offset_sigma_s = 0.02;
  double max_along_track_sigma_m = 0.15;
  bool operator==(const ClockSearchConfig&) const = default;
};

/// Velocity on a uniform grid: t_s[k] = t0_s + k·grid_s; a sample is invalid where the
/// timeline has a gap (no interpolation across it).
struct MotionProfile {
  double t0_s = 0.0, grid_s = 0.1;
  std::vector<Eigen::Vector3d> velocity;
  std::vector<char> valid;
  size_t size() const { return velocity.size(); }
};

MotionProfile motionProfile(const TimedPositions& line, double grid_s, double max_gap_s);

/// Position at time t interpolated linearly between the samples around it; false outside the
/// line or across a gap longer than `max_gap_s`.
bool positionAt(const TimedPositions& line, double t, double max_gap_s, Eigen::Vector3d& p);

struct OffsetCandidate {
  std::string source;  ///< startup_dtw, startup_refined, correlation, windows
  double offset_s = 0.0;
  double correlation = 0.0;  ///< profile correlation at this offset (NaN when not computed)
  double score_m = 0.0;      ///< median local-fit RMSE over the session's segments
};

/// The highest local maxima of the profiles' correlation over offsets in
/// [centre − half_range, centre + half_range], at least 2 s apart, best first.
std::vector<OffsetCandidate> correlationPeaks(const MotionProfile& odometry,
                                              const MotionProfile& rtk, double centre_s,
                                              double half_range_s, int max_peaks);

/// Centres of the excitation windows on the odometry profile: where the acceleration changes
/// by at least `min_jerk` within 1 s, strongest first, `window_s` apart, in time order.
std::vector<double> excitationCentres(const MotionProfile& odometry, double min_jerk_mps2,
                                      double window_s, int max_windows);

struct LocalFit {
  double score_m = 0.0;  ///< mean over segments of the similarity-fit RMSE, worst tenth left out
  double fixed_rmse_m = 0.0;  ///< RMS of the residuals of RTK-fixed pairs over all segments
  size_t segments = 0, pairs = 0, fixed_pairs = 0;
};

/// Odometry positions `src` and RTK positions `dst` at the same (odometry-clock) times,
/// split into segments of `segment_s`, each fitted by a similarity transform.
LocalFit localFit(const std::vector<double>& t_s, const std::vector<Eigen::Vector3d>& src,
                  const std::vector<Eigen::Vector3d>& dst, const std::vector<char>& fixed,
                  double segment_s);

/// The pooled whole-flight fit of the clock offset (see ClockSearchConfig::pooled_refinement).
struct PooledFit {
  double offset_s = 0.0;
  double sigma_s = 0.0;  ///< from the objective's curvature, widened for correlated residuals
  double rms_m = 0.0;    ///< RMS residual at the minimum
  size_t segments = 0, scans = 0;  ///< 0 segments: the fit did not run
};

/// What the whole-flight search considered for one session (report.json, the RTK dock).
struct ClockEvidence {
  std::vector<OffsetCandidate> candidates;       ///< every offset scored, chosen one included
  std::string chosen;                            ///< source of the offset used
  std::vector<double> window_centres_s;          ///< odometry clock
  std::vector<double> window_offsets_s;          ///< per-window estimate, same order
  double window_median_s = 0.0, spread_s = 0.0;  ///< spread: 1.4826 × MAD of the windows
  /// Largest distance from the offset used to an independent estimate of the same basin (the
  /// excitation windows' joint refinement, the windows' median); where the pooled fit decides,
  /// half of it enters the σ.
  double disagreement_s = 0.0;
  double half_range_s = 0.0;  ///< of the coarse search that was run
  bool retried_wide = false;  ///< the first result was suspect and the search was widened
  PooledFit pooled;
};

/// The result's own check: the local fit of odometry onto the GP means at the chosen offset.
struct RtkSelfCheck {
  double fixed_rmse_m = 0.0;      ///< on RTK-fixed epochs (all epochs when none is fixed)
  double reported_sigma_m = 0.0;  ///< median reported horizontal σ of those epochs
  double ratio = 0.0;             ///< fixed_rmse / reported σ
  double score_m = 0.0;           ///< LocalFit::score_m over all epochs
  /// The misfit 0.2 s off the offset over the misfit at it (computed only above the floor).
  double sharpness = 0.0;
  size_t pairs = 0;
  bool suspect = false;
  std::string reason;  ///< empty when not suspect
};

/// The local fit at `offset` with RTK positions interpolated linearly between its samples
/// (never across more than `max_gap_s`), on odometry samples at least `spacing_s` apart: cheap
/// enough to score every candidate over the whole session. `fixed_only`: only pairs between
/// two RTK-fixed samples.
LocalFit interpolatedFit(const TimedPositions& odometry, const TimedPositions& rtk,
                         const std::vector<char>& rtk_fixed, double offset_s, double segment_s,
                         double max_gap_s, double spacing_s = 0.2, bool fixed_only = false);

/// Squared residuals, summed, of dst ≈ s·R·src + a + p(t − t̄): a similarity plus a drift
/// polynomial of `drift_degree` in time (1: the velocity bias, constant over the segment; 2: a
/// bias that changes too, the odometry's error over tens of seconds at several times the presets'
/// drift), fitted exactly by variable projection. An offset error survives it wherever the
/// velocity changes direction or size, which neither term can follow.
double driftFreeSquares(const std::vector<Eigen::Vector3d>& src,
                        const std::vector<Eigen::Vector3d>& dst, const std::vector<double>& t_s,
                        int drift_degree = 2);

/// Median and 1.4826 × median absolute deviation.
void robustSpread(std::vector<double> values, double& median, double& spread);

}  // namespace umf::rtk
