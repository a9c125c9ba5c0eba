// One file for one estimator (~740 lines, over the ~450 the project aims at): every candidate
// clock offset (start-up DTW, the correlation peaks, the excitation windows, the pooled
// refinement) is computed on the same AlignmentContext (samples, timelines, the GP fitted
// once) and scored by the same whole-session fit, then checked by the same self-check.
// Splitting it would move that context into a header with this file as its only user.
#include "rtk/time_alignment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

namespace umf::rtk {
namespace {

// Scan indices used to pair with RTK: from a little before the motion start to its window end.
std::vector<size_t> pairingScans(const Trajectory& poses, const MotionWindow& w, double lead_s) {
  std::vector<size_t> scans;
  const double t0 = w.t_s.front() - lead_s, t1 = w.t_s.back();
  for (size_t i = 0; i < poses.size(); ++i)
    if (poses[i].t_s >= t0 && poses[i].t_s <= t1) scans.push_back(i);
  return scans;
}

// RMSE of the similarity fit (scale-free) between the scan positions and the GP mean at
// t_scan − offset.
double pairingResidual(const SessionRtkInput& in, const std::vector<GpSample>& samples,
                       const GpHyper& hyper, const std::vector<size_t>& scans, double offset,
                       const TimeAlignmentConfig& c) {
  std::vector<double> queries;
  for (size_t i : scans) queries.push_back(in.poses[i].t_s - offset);
  const auto predictions = predict(samples, hyper, queries, c.gp);
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t k = 0; k < scans.size(); ++k)
    if (predictions[k].valid && !predictions[k].in_gap) {
      src.push_back(in.poses[scans[k]].T_world_body.translation());
      dst.push_back(predictions[k].mean);
    }
  return similarityResidual(src, dst);
}

// Mean of the matched timestamp differences over the warping path. Each odometry sample is
// matched once (its first pair); its RTK time is read where the RTK displacement equals its
// own, interpolated between the matched sample and its neighbour inside the window, so that
// the 10 Hz / 5 Hz sampling does not bias the mean by up to half an RTK interval. Pairs on
// the nearly stationary start of the ramp (displacement change under 5 cm per sample) carry
// no timing information and are left out, and so are the window-boundary matches.
double pathOffset(const DtwResult& result, const MotionWindow& odom, const MotionWindow& rtk) {
  std::vector<double> offsets;
  int last_i = -1;
  for (const auto& [i, j] : result.path) {
    if (i == last_i) continue;
    last_i = i;
    const double d = odom.displacement_m[size_t(i)];
    const auto& rd = rtk.displacement_m;
    const size_t a =
        (j > 0 && (d < rd[size_t(j)] || size_t(j) + 1 >= rd.size())) ? size_t(j) - 1 : size_t(j);
    const size_t b = std::min(a + 1, rd.size() - 1);
    if (b == a || rd[b] - rd[a] < 0.05) continue;
    // A match far outside its RTK interval is a window-boundary artefact (the path must end
    // at both windows' last samples), not a timing measurement.
    const double w = (d - rd[a]) / (rd[b] - rd[a]);
    if (w < -0.5 || w > 1.5) continue;
    const double t_rtk = rtk.t_s[a] + w * (rtk.t_s[b] - rtk.t_s[a]);
    offsets.push_back(odom.t_s[size_t(i)] - t_rtk);
  }
  if (offsets.empty()) {  // degenerate: plain mean over the path
    double sum = 0.0;
    for (const auto& [i, j] : result.path) sum += odom.t_s[size_t(i)] - rtk.t_s[size_t(j)];
    return sum / double(result.path.size());
  }
  // The median of the matched differences: a few pairs on noisy or float samples would pull
  // the mean by tens of milliseconds.
  std::nth_element(offsets.begin(), offsets.begin() + long(offsets.size() / 2), offsets.end());
  return offsets[offsets.size() / 2];
}

double goldenSection(const std::function<double(double)>& f, double a, double b, int iterations);

// The best of a scan over [centre − half, centre + half] in `step`s, refined by golden section
// within one step of it.
double scanThenGolden(const std::function<double(double)>& f, double centre, double half,
                      double step) {
  double best = centre, best_value = f(centre);
  for (double d = -half; d <= half + 1e-9; d += step) {
    const double v = f(centre + d);
    if (v < best_value) best_value = v, best = centre + d;
  }
  return goldenSection(f, best - step, best + step, 20);
}

double goldenSection(const std::function<double(double)>& f, double a, double b, int iterations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < iterations; ++k) {
    if (f1 < f2)
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    else
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
  }
  return 0.5 * (a + b);
}

}  // namespace

GpConfig gpConfigFor(const GpConfig& config, const std::vector<io::RtkSample>& rtk) {
  std::vector<double> dt;
  for (size_t i = 1; i < rtk.size(); ++i) dt.push_back(rtk[i].t_s - rtk[i - 1].t_s);
  GpConfig out = config;
  if (dt.empty()) return out;
  std::nth_element(dt.begin(), dt.begin() + long(dt.size() / 2), dt.end());
  // A 1 Hz receiver leaves every scan half a second from its nearest fix: not a dropout. A
  // 20 Hz receiver's second without a sample is one: its GP (short ℓ) strays by decimetres
  // half a second from the last sample, which moved a take-off's clock offset by 50–80 ms
  // (random-2026-8). So the tolerance is 1.5 intervals, within [0.75 intervals, max_gap_s].
  const double interval = dt[dt.size() / 2];
  out.max_gap_s = std::max(0.75 * interval, std::min(config.max_gap_s, 1.5 * interval));
  return out;
}

std::vector<Eigen::Vector3d> predictionVelocities(const std::vector<GpPrediction>& predictions) {
  std::vector<Eigen::Vector3d> velocity(predictions.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < predictions.size(); ++i) {
    const size_t a = i > 0 ? i - 1 : i, b = std::min(i + 1, predictions.size() - 1);
    const double dt = predictions[b].t_s - predictions[a].t_s;
    if (dt > 0.0 && predictions[a].valid && predictions[b].valid)
      velocity[i] = (predictions[b].mean - predictions[a].mean) / dt;
  }
  return velocity;
}

void addTimingVariance(std::vector<GpPrediction>& predictions, double sigma_s) {
  if (sigma_s <= 0.0 || predictions.size() < 2) return;
  const std::vector<Eigen::Vector3d> velocity = predictionVelocities(predictions);
  for (size_t i = 0; i < predictions.size(); ++i)
    predictions[i].variance += sigma_s * sigma_s * velocity[i].cwiseAbs2();
}

double speedQuantile(const Trajectory& poses, double q) {
  std::vector<double> speeds;
  for (size_t i = 1; i < poses.size(); ++i) {
    const double dt = poses[i].t_s - poses[i - 1].t_s;
    if (dt <= 0.0) continue;
    const Eigen::Vector3d step =
        poses[i].T_world_body.translation() - poses[i - 1].T_world_body.translation();
    speeds.push_back(step.norm() / dt);
  }
  if (speeds.empty()) return 0.0;
  const size_t k = std::min(speeds.size() - 1, size_t(std::clamp(q, 0.0, 1.0) * speeds.size()));
  std::nth_element(speeds.begin(), speeds.begin() + long(k), speeds.end());
  return speeds[k];
}

double offsetSigma(const TimeAlignmentConfig& c) {
  if (!c.estimate_offset) return c.nominal_offset_sigma_s;
  return c.refine ? c.refined_offset_sigma_s : c.dtw_offset_sigma_s;
}

SessionRtkResult reframeRtk(const SessionRtkResult& result, const Eigen::Isometry3d& T_new_old) {
  SessionRtkResult out = result;
  if (!out.ok) return out;
  out.T_root_enu = T_new_old * result.T_root_enu;
  const Eigen::Matrix3d R = T_new_old.linear();
  for (auto& m : out.mean_root) m = T_new_old * m;
  for (auto& c : out.cov_root) c = R * c * R.transpose();
  return out;
}

namespace {

// What every estimate of one session shares: the RTK samples in ENU, both timelines, the
// start-up window and the GP fitted once.
struct AlignmentContext {
  const SessionRtkInput& in;
  const TimeAlignmentConfig& c;  ///< c.gp adapted to the receiver's rate (gpConfigFor)
  std::vector<GpSample> samples;
  TimedPositions rtk_line, odom_line;
  std::vector<char> rtk_fixed;
  bool score_fixed_only = false;  ///< see ClockSearchConfig::score_fixed_min_fraction
  double rtk_max_gap_s = 1.0;
  MotionWindow odometry_window;
  const ProgressSink* progress = nullptr;
  /// Cancelled: every objective returns at once, so that a search ends within one evaluation
  /// and alignSessionRtk can give up at its next phase.
  bool stopped() const { return progress && progress->cancelled(); }
};

// Median sample interval of the RTK log, and from it how far apart two samples may be for a
// straight line between them to stand for the flight (2.5 intervals, at least 0.6 s).
double rtkInterpolationGap(const TimedPositions& line) {
  std::vector<double> dt;
  for (size_t i = 1; i < line.t_s.size(); ++i) dt.push_back(line.t_s[i] - line.t_s[i - 1]);
  if (dt.empty()) return 1.0;
  std::nth_element(dt.begin(), dt.begin() + long(dt.size() / 2), dt.end());
  return std::max(0.6, 2.5 * dt[dt.size() / 2]);
}

// The paper's estimate: DTW on the start-up windows, then the sub-sample refinement.
void startupOffset(AlignmentContext& x, SessionRtkResult& out,
                   std::vector<OffsetCandidate>& candidates) {
  const auto& c = x.c;
  MotionWindowConfig short_window = c.window;
  short_window.window_s = std::min(c.dtw_window_s, c.window.window_s);
  const auto odom_dtw = motionWindow(x.odom_line, short_window);
  const auto rtk_dtw = motionWindow(x.rtk_line, short_window);
  if (!odom_dtw || !rtk_dtw) {
    out.message = x.in.name + ": DTW window: " +
                  (odom_dtw ? rtk_dtw.error().message : odom_dtw.error().message);
    return;
  }
  out.odometry_window = *odom_dtw, out.rtk_window = *rtk_dtw;
  out.dtw = dtw(odom_dtw->displacement_m, rtk_dtw->displacement_m, c.dtw);
  out.offset_dtw_s = pathOffset(out.dtw, *odom_dtw, *rtk_dtw);
  out.offset_refined_s = out.offset_dtw_s;
  candidates.push_back({"startup_dtw", out.offset_dtw_s, std::nan(""), 0.0});
  if (!c.refine) return;
  // Timing information is in the speed changes: the hover-to-ramp start carries most of it,
  // and the short DTW window keeps the odometry's slow drift out of the comparison.
  MotionWindowConfig refine_window = c.window;
  refine_window.window_s = c.refine_window_s;
  const auto odom_refine = motionWindow(x.odom_line, refine_window);
  const auto refine_scans =
      pairingScans(x.in.poses, odom_refine ? *odom_refine : x.odometry_window, c.hover_lead_s);
  auto residual = [&](double offset) {
    if (x.stopped()) return 0.0;
    return pairingResidual(x.in, x.samples, out.gp.hyper, refine_scans, offset, c);
  };
  // A coarse scan guards against a local minimum, then golden-section search.
  double best = out.offset_dtw_s, best_value = residual(best);
  for (double d = -c.refine_half_range_s; d <= c.refine_half_range_s + 1e-9; d += 0.02) {
    const double v = residual(out.offset_dtw_s + d);
    if (v < best_value) best_value = v, best = out.offset_dtw_s + d;
  }
  out.offset_refined_s = goldenSection(residual, best - 0.02, best + 0.02, 30);
  candidates.push_back({"startup_refined", out.offset_refined_s, std::nan(""), 0.0});
}

double interpolatedScore(const AlignmentContext& x, double offset) {
  if (x.stopped()) return 0.0;
  return interpolatedFit(x.odom_line, x.rtk_line, x.rtk_fixed, offset, x.c.clock.segment_s,
                         x.rtk_max_gap_s, 0.2, x.score_fixed_only)
      .score_m;
}

// Correlation peaks around the nominal offset and around the offset that lines up the two
// logs' first samples, each refined on the whole-flight score.
void correlationCandidates(const AlignmentContext& x, double half_range_s,
                           std::vector<OffsetCandidate>& candidates) {
  const auto& cc = x.c.clock;
  const auto odom = motionProfile(x.odom_line, cc.grid_s, x.c.window.max_gap_s);
  const auto rtk = motionProfile(x.rtk_line, cc.grid_s, x.rtk_max_gap_s);
  std::vector<double> centres{x.c.nominal_offset_s};
  const double starts = x.odom_line.t_s.front() - x.rtk_line.t_s.front();
  if (std::abs(starts - x.c.nominal_offset_s) > half_range_s) centres.push_back(starts);
  for (double centre : centres)
    for (auto peak : correlationPeaks(odom, rtk, centre, half_range_s, cc.max_peaks)) {
      // A broad correlation peak can sit tenths of a second off: scan ±1 s, then narrow down.
      auto score = [&](double offset) { return interpolatedScore(x, offset); };
      peak.offset_s = scanThenGolden(score, peak.offset_s, 1.0, 0.05);
      candidates.push_back(peak);
    }
}

// The local fit of the odometry onto the GP means at `offset` over the whole session.
LocalFit gpLocalFit(const AlignmentContext& x, const GpHyper& hyper, double offset,
                    double segment_s, bool fixed_only = false) {
  if (x.stopped()) return {};
  std::vector<size_t> scans;
  std::vector<double> queries;
  double last = -1e300;
  for (size_t i = 0; i < x.in.poses.size(); ++i)
    if (x.in.poses[i].t_s >= last + 0.2)
      last = x.in.poses[i].t_s, scans.push_back(i), queries.push_back(last - offset);
  const auto predictions = predict(x.samples, hyper, queries, x.c.gp);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<char> fixed;
  for (size_t k = 0; k < scans.size(); ++k) {
    const auto& p = predictions[k];
    if (!p.valid || p.in_gap || (fixed_only && p.fix != io::FixType::RtkFixed)) continue;
    t.push_back(x.in.poses[scans[k]].t_s);
    src.push_back(x.in.poses[scans[k]].T_world_body.translation());
    dst.push_back(p.mean), fixed.push_back(p.fix == io::FixType::RtkFixed);
  }
  return localFit(t, src, dst, fixed, segment_s);
}

// How much worse the self-check's fit gets 0.2 s either side of the offset (the smaller of
// the two ratios).
double offsetSharpness(const AlignmentContext& x, const SessionRtkResult& out,
                       const LocalFit& at_offset, bool fixed_only) {
  const auto misfit = [&](const LocalFit& f) { return fixed_only ? f.fixed_rmse_m : f.score_m; };
  const double here = std::max(misfit(at_offset), 1e-6);
  double sharpness = 1e9;
  for (double d : {-0.2, 0.2})
    sharpness = std::min(
        sharpness,
        misfit(gpLocalFit(x, out.gp.hyper, out.offset_s + d, x.c.clock.check_segment_s)) / here);
  return sharpness;
}

// The scans of the excitation window around `centre`, empty when the window reaches into a
// dropout at `around` (it would compare a fraction of itself).
std::vector<size_t> windowScans(const AlignmentContext& x, const GpHyper& hyper, double centre,
                                double around) {
  std::vector<size_t> scans;
  const double half = 0.5 * x.c.clock.excitation_window_s;
  for (size_t i = 0; i < x.in.poses.size(); ++i)
    if (std::abs(x.in.poses[i].t_s - centre) <= half) scans.push_back(i);
  std::vector<double> queries;
  for (size_t i : scans) queries.push_back(x.in.poses[i].t_s - around);
  size_t covered = 0;
  for (const auto& p : predict(x.samples, hyper, queries, x.c.gp)) covered += p.valid && !p.in_gap;
  if (double(covered) < 0.95 * double(scans.size())) scans.clear();
  return scans;
}

// The scans of every usable excitation window of the session.
std::vector<std::vector<size_t>> excitationScans(const AlignmentContext& x, const GpHyper& hyper,
                                                 double around) {
  const auto& cc = x.c.clock;
  const auto odom = motionProfile(x.odom_line, cc.grid_s, x.c.window.max_gap_s);
  std::vector<std::vector<size_t>> out;
  for (double centre :
       excitationCentres(odom, cc.min_jerk_mps2, cc.excitation_window_s, cc.max_windows))
    if (auto scans = windowScans(x, hyper, centre, around); !scans.empty())
      out.push_back(std::move(scans));
  return out;
}

// The offset minimising the pairing residual of one excitation window, near `around`.
double windowOffset(const AlignmentContext& x, const GpHyper& hyper, double centre, double around) {
  if (x.stopped()) return std::nan("");
  const auto scans = windowScans(x, hyper, centre, around);
  if (scans.empty()) return std::nan("");
  auto residual = [&](double offset) {
    return pairingResidual(x.in, x.samples, hyper, scans, offset, x.c);
  };
  double best = around, best_value = residual(best);
  for (double d = -0.24; d <= 0.24 + 1e-9; d += 0.03) {
    const double v = residual(around + d);
    if (v < best_value) best_value = v, best = around + d;
  }
  if (best_value >= 1e8) return std::nan("");  // the window has no RTK
  return goldenSection(residual, best - 0.03, best + 0.03, 24);
}

// Every excitation window's own estimate near `around`, their median and spread.
void windowEstimates(const AlignmentContext& x, const GpHyper& hyper, double around,
                     ClockEvidence& evidence) {
  const auto& cc = x.c.clock;
  const auto odom = motionProfile(x.odom_line, cc.grid_s, x.c.window.max_gap_s);
  evidence.window_centres_s.clear(), evidence.window_offsets_s.clear();
  for (double centre :
       excitationCentres(odom, cc.min_jerk_mps2, cc.excitation_window_s, cc.max_windows)) {
    const double offset = windowOffset(x, hyper, centre, around);
    if (!std::isfinite(offset)) continue;
    evidence.window_centres_s.push_back(centre);
    evidence.window_offsets_s.push_back(offset);
  }
  robustSpread(evidence.window_offsets_s, evidence.window_median_s, evidence.spread_s);
}

// The scans whose RTK is fixed and covered for every offset within ±reach of `around`, cut
// into segments of `segment_s` (each at least 8 scans): the pooled refinement's support. The
// set is chosen once, so that the objective does not jump where a scan enters or leaves it.
std::vector<std::vector<size_t>> pooledSegments(const AlignmentContext& x, const GpHyper& hyper,
                                                double around, double reach, double segment_s) {
  std::vector<char> usable(x.in.poses.size(), 1);
  for (double d : {-reach, 0.0, reach}) {
    std::vector<double> queries;
    for (const auto& p : x.in.poses) queries.push_back(p.t_s - around - d);
    const auto predictions = predict(x.samples, hyper, queries, x.c.gp);
    for (size_t i = 0; i < predictions.size(); ++i) {
      const auto& p = predictions[i];
      usable[i] = usable[i] && p.valid && !p.in_gap && p.fix == io::FixType::RtkFixed;
    }
  }
  std::vector<std::vector<size_t>> segments;
  std::vector<size_t> current;
  for (size_t i = 0; i < x.in.poses.size(); ++i) {
    if (!usable[i]) continue;
    if (!current.empty() && x.in.poses[i].t_s >= x.in.poses[current.front()].t_s + segment_s) {
      if (current.size() >= 8) segments.push_back(current);
      current.clear();
    }
    current.push_back(i);
  }
  if (current.size() >= 8) segments.push_back(current);
  return segments;
}

// The GP mean on a 20 ms grid over every segment's RTK times for offsets within ±reach of
// `around`: one prediction pass, after which each evaluation of the pooled objective only
// interpolates (linearly: under 0.3 mm in a 5 m/s² turn) instead of predicting every scan.
constexpr double kPooledGridS = 0.02;

TimedPositions pooledMeanGrid(const AlignmentContext& x, const GpHyper& hyper,
                              const std::vector<std::vector<size_t>>& segments, double around,
                              double reach) {
  std::vector<double> queries;
  for (const auto& segment : segments) {
    const double t0 = x.in.poses[segment.front()].t_s - around - reach - kPooledGridS;
    const double t1 = x.in.poses[segment.back()].t_s - around + reach + kPooledGridS;
    double t = queries.empty() ? t0 : std::max(t0, queries.back() + kPooledGridS);
    for (; t <= t1; t += kPooledGridS) queries.push_back(t);
  }
  TimedPositions grid;
  for (const auto& p : predict(x.samples, hyper, queries, x.c.gp))
    grid.t_s.push_back(p.t_s), grid.p.push_back(p.mean);
  return grid;
}

// The pooled objective: over the segments, the squared residuals of the scan positions against
// the GP means at t_scan − offset after each segment's similarity-plus-drift fit.
double pooledResidual(const AlignmentContext& x, const TimedPositions& mean_grid,
                      const std::vector<std::vector<size_t>>& segments, double offset) {
  if (x.stopped()) return 0.0;
  double sum = 0.0;
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<double> t;
  for (const auto& segment : segments) {
    src.clear(), dst.clear(), t.clear();
    for (size_t i : segment) {
      Eigen::Vector3d mean;
      if (!positionAt(mean_grid, x.in.poses[i].t_s - offset, 1.5 * kPooledGridS, mean)) continue;
      src.push_back(x.in.poses[i].T_world_body.translation());
      dst.push_back(mean);
      t.push_back(x.in.poses[i].t_s);
    }
    sum += driftFreeSquares(src, dst, t, x.c.clock.pooled_drift_degree);
  }
  return sum;
}

// The pooled refinement near `around` and its σ: the curvature of the objective at its minimum
// gives the least-squares σ for independent residuals; neighbouring scans' residuals share the
// odometry's drift, so it is widened by √(scans per correlation time). Empty without fixed RTK.
std::optional<PooledFit> pooledEstimate(const AlignmentContext& x, const GpHyper& hyper,
                                        double around) {
  const auto& cc = x.c.clock;
  const auto segments =
      pooledSegments(x, hyper, around, cc.pooled_half_range_s + 0.05, cc.pooled_segment_s);
  PooledFit e;
  double seconds = 0.0;
  for (const auto& segment : segments) {
    e.scans += segment.size();
    seconds += x.in.poses[segment.back()].t_s - x.in.poses[segment.front()].t_s;
  }
  if (segments.empty() || seconds <= 0.0) return std::nullopt;
  e.segments = segments.size();
  const auto mean_grid = pooledMeanGrid(x, hyper, segments, around, cc.pooled_half_range_s + 0.05);
  auto objective = [&](double offset) { return pooledResidual(x, mean_grid, segments, offset); };
  const double step = 0.01;
  e.offset_s = scanThenGolden(objective, around, cc.pooled_half_range_s, step);
  const double f0 = objective(e.offset_s);
  const double curvature =
      (objective(e.offset_s + step) + objective(e.offset_s - step) - 2.0 * f0) / (step * step);
  // Three coordinates per scan, ten parameters per segment (similarity and drift rate).
  const double dof = std::max(1.0, 3.0 * double(e.scans) - 10.0 * double(e.segments));
  const double per_correlation = std::max(1.0, cc.residual_correlation_s * e.scans / seconds);
  e.sigma_s = curvature > 0.0 ? std::sqrt(f0 / dof / (0.5 * curvature) * per_correlation)
                              : cc.pooled_half_range_s;
  e.rms_m = std::sqrt(f0 / double(e.scans));
  return e;
}

// On flights whose turns are flown at constant speed most of the motion is a rotation that a
// local fit absorbs, and estimators that weigh the flight differently then disagree by tens
// of milliseconds. Where the pooled fit decides, half its largest disagreement with the
// excitation windows is added to its σ (in quadrature): over the 40-survey proving ground the
// 95th percentile of |error| / σ goes from 2.8 to 2.3. The start-up estimate, sharp where it
// holds, already carries its disagreement with the pooled fit.
void widenByDisagreement(const std::vector<OffsetCandidate>& candidates, SessionRtkResult& out) {
  constexpr double kSameBasinS = 0.3;
  std::vector<double> independent;
  for (const auto& k : candidates)
    if (k.source == "excitation_windows") independent.push_back(k.offset_s);
  if (!out.clock.window_offsets_s.empty()) independent.push_back(out.clock.window_median_s);
  double disagreement = 0.0;
  for (double e : independent)
    if (std::abs(e - out.offset_s) < kSameBasinS)
      disagreement = std::max(disagreement, std::abs(e - out.offset_s));
  out.clock.disagreement_s = disagreement;
  if (out.clock.chosen == "pooled")
    out.offset_sigma_s = std::hypot(out.offset_sigma_s, 0.5 * disagreement);
}

// The offset used and its σ: the start-up estimate while the whole flight does not score
// another candidate clearly better, else the median of the windows around the best one.
void estimateOffset(const AlignmentContext& x, double half_range_s, SessionRtkResult& out,
                    std::vector<OffsetCandidate> candidates) {
  const auto& cc = x.c.clock;
  out.clock = {};
  out.clock.half_range_s = half_range_s;
  correlationCandidates(x, half_range_s, candidates);
  for (auto& k : candidates) k.score_m = interpolatedScore(x, k.offset_s);
  if (candidates.empty()) return;
  auto best = std::min_element(candidates.begin(), candidates.end(),
                               [](const auto& a, const auto& b) { return a.score_m < b.score_m; });
  // The start-up estimate fails by seconds when it fails (the two logs' first motions are not
  // the same motion): it is kept unless the best candidate lies farther off and scores
  // clearly better, since over minutes the odometry's drift blurs the score's minimum.
  const OffsetCandidate* chosen = &*best;
  for (const auto& k : candidates) {
    if (k.source != (x.c.refine ? "startup_refined" : "startup_dtw")) continue;
    const bool close = std::abs(k.offset_s - best->offset_s) < cc.keep_startup_within_s;
    const bool similar = k.score_m <= 1.1 * best->score_m + cc.keep_startup_tolerance_m;
    const bool not_much_worse =
        k.score_m <= cc.keep_startup_max_ratio * best->score_m + cc.keep_startup_tolerance_m;
    if ((close || similar) && not_much_worse) chosen = &k;
  }
  out.offset_s = chosen->offset_s;
  out.clock.chosen = chosen->source;
  windowEstimates(x, out.gp.hyper, out.offset_s, out.clock);
  const size_t windows = out.clock.window_offsets_s.size();
  if (chosen->source.rfind("startup", 0) != 0) {
    // Not the start-up estimate: refined where the flight's motion changes, all excitation
    // windows at once (the long segments that pick a candidate blur its minimum by tens of
    // milliseconds; one window alone scatters by 5–15 ms); without such windows, on the GP
    // means over the whole flight.
    const auto windows_scans = excitationScans(x, out.gp.hyper, out.offset_s);
    auto windows_score = [&](double offset) {
      double sum = 0.0;
      for (const auto& scans : windows_scans)
        if (!x.stopped()) sum += pairingResidual(x.in, x.samples, out.gp.hyper, scans, offset, x.c);
      return sum / double(std::max<size_t>(1, windows_scans.size()));
    };
    auto flight_score = [&](double offset) {
      return gpLocalFit(x, out.gp.hyper, offset, x.c.clock.segment_s, x.score_fixed_only).score_m;
    };
    const bool by_windows = windows_scans.size() >= 2;
    const double flight = scanThenGolden(flight_score, out.offset_s, 0.1, 0.01);
    candidates.push_back({"whole_flight", flight, std::nan(""), interpolatedScore(x, flight)});
    double refined = flight;
    if (by_windows) {
      refined = scanThenGolden(windows_score, out.offset_s, 0.3, 0.02);
      candidates.push_back(
          {"excitation_windows", refined, std::nan(""), interpolatedScore(x, refined)});
    }
    const std::string source = by_windows ? "excitation_windows" : "whole_flight";
    out.offset_s = refined, out.clock.chosen = source;
    windowEstimates(x, out.gp.hyper, out.offset_s, out.clock);
  }
  // The windows' agreement is the offset's uncertainty: their spread over √n, the standard
  // error of an estimate that pools them (one window alone scatters by 5–15 ms on `small`
  // where the refined start-up is 2 ms off). The configured σ is its floor, and a flight
  // without three excitations keeps at least the DTW-only σ.
  const double floor_s =
      windows >= 3 ? offsetSigma(x.c) : std::max(offsetSigma(x.c), x.c.dtw_offset_sigma_s);
  const double windows_s = windows >= 3 ? out.clock.spread_s / std::sqrt(double(windows)) : 0.0;
  out.offset_sigma_s = std::max(floor_s, windows_s);
  const auto pooled =
      cc.pooled_refinement ? pooledEstimate(x, out.gp.hyper, out.offset_s) : std::nullopt;
  if (pooled) {
    candidates.push_back(
        {"pooled", pooled->offset_s, std::nan(""), interpolatedScore(x, pooled->offset_s)});
    out.clock.pooled = *pooled;
    const bool startup = out.clock.chosen.rfind("startup", 0) == 0;
    // The pooled fit only checks the estimate it started from (their disagreement its σ)
    // where that estimate is the sharper one: a start-up estimate that holds (the drone
    // accelerates from rest before the odometry has drifted: 0.6–2 ms on `small` where the
    // pooled fit is 2–11 ms off), or a whole-flight / excitation-window one when the pooled fit
    // has too little fixed RTK for its drift terms (one or two segments).
    const bool pooled_checks =
        startup ? std::abs(pooled->offset_s - out.offset_s) <= cc.startup_max_disagreement_s
                : pooled->segments < size_t(cc.pooled_min_segments);
    if (pooled_checks) {
      out.offset_sigma_s =
          std::max(out.offset_sigma_s, 0.5 * std::abs(pooled->offset_s - out.offset_s));
    } else {
      // Farther apart than either scatters, the start-up estimate is the one that failed (a
      // take-off refined on a few 1 Hz samples, or next to a dropout): the whole flight decides.
      out.offset_s = pooled->offset_s, out.clock.chosen = "pooled";
      out.offset_sigma_s = std::max(offsetSigma(x.c), pooled->sigma_s);
    }
  }
  widenByDisagreement(candidates, out);
  out.clock.candidates = std::move(candidates);
}

// Predictions at every scan, the RTK-to-scene transform from the start-up window (or, when
// RTK misses the start-up, from the first 30 s it covers) and the result's self-check.
bool predictAndFit(const AlignmentContext& x, SessionRtkResult& out) {
  const auto& c = x.c;
  std::vector<double> queries;
  for (const auto& p : x.in.poses) queries.push_back(p.t_s - out.offset_s);
  out.predictions = predict(x.samples, out.gp.hyper, queries, c.gp);
  addTimingVariance(out.predictions, out.offset_sigma_s);
  auto usable = [&](size_t i) { return out.predictions[i].valid && !out.predictions[i].in_gap; };
  std::vector<size_t> scans;
  for (size_t i : pairingScans(x.in.poses, x.odometry_window, c.hover_lead_s))
    if (usable(i)) scans.push_back(i);
  if (scans.size() < 10) {
    scans.clear();
    double first = std::nan("");
    for (size_t i = 0; i < x.in.poses.size(); ++i)
      if (usable(i)) {
        if (std::isnan(first)) first = x.in.poses[i].t_s;
        if (x.in.poses[i].t_s > first + 30.0) break;
        scans.push_back(i);
      }
  }
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<bool> fixed;
  for (size_t i : scans) {
    src.push_back(x.in.poses[i].T_world_body.translation());
    dst.push_back(out.predictions[i].mean);
    // The scan is on a fixed segment when its nearest RTK sample is RTK-fixed.
    const auto window = localWindow(x.samples, queries[i], 1);
    bool all_fixed = !window.empty();
    for (size_t k : window) all_fixed = all_fixed && x.in.rtk[k].fix == io::FixType::RtkFixed;
    fixed.push_back(all_fixed);
  }
  const auto fit = rigidAlign(src, dst, c.align_mode);
  if (!fit.ok) {
    out.message = x.in.name +
                  ": too few RTK predictions in the start-up window for the RTK-to-scene transform";
    return false;
  }
  out.pairs_used = src.size();
  out.yaw_only = fit.yaw_only;
  out.T_root_enu = fit.T_dst_src.inverse();
  out.residual_rmse_m = fit.rmse_m, out.residual_max_m = fit.max_m;
  double fixed_sum = 0.0;
  int fixed_n = 0;
  for (size_t k = 0; k < fixed.size(); ++k)
    if (fixed[k]) fixed_sum += fit.residuals_m[k] * fit.residuals_m[k], ++fixed_n;
  out.residual_fixed_rmse_m = fixed_n ? std::sqrt(fixed_sum / fixed_n) : 0.0;
  out.mean_root.clear(), out.cov_root.clear();
  const Eigen::Matrix3d R = out.T_root_enu.linear();
  for (const auto& p : out.predictions) {
    out.mean_root.push_back(out.T_root_enu * p.mean);
    out.cov_root.push_back(R * p.variance.asDiagonal() * R.transpose());
  }
  return true;
}

// The local fit of the odometry onto the GP means over the whole session, against the σ the
// receiver reported for those epochs.
RtkSelfCheck selfCheck(const AlignmentContext& x, const SessionRtkResult& out) {
  const auto& cc = x.c.clock;
  const auto fit = gpLocalFit(x, out.gp.hyper, out.offset_s, cc.check_segment_s);
  RtkSelfCheck check;
  check.score_m = fit.score_m;
  check.pairs = fit.pairs;
  const bool any_fixed = fit.fixed_pairs >= 20;
  std::vector<double> sigmas;
  for (const auto& g : x.samples)
    if (!any_fixed || g.fix == io::FixType::RtkFixed) sigmas.push_back(g.sigma_h_m);
  double spread = 0.0;
  robustSpread(sigmas, check.reported_sigma_m, spread);
  check.fixed_rmse_m = any_fixed ? fit.fixed_rmse_m : fit.score_m;
  check.ratio = check.fixed_rmse_m / std::max(check.reported_sigma_m, 1e-3);
  char text[200];
  if (!std::isfinite(check.fixed_rmse_m)) {
    check.suspect = true;
    check.reason = "no segment of the flight has RTK to compare with";
  } else if (check.ratio > cc.suspect_ratio && check.fixed_rmse_m > cc.suspect_floor_m &&
             (check.fixed_rmse_m > cc.suspect_ceiling_m ||
              (check.sharpness = offsetSharpness(x, out, fit, any_fixed)) < cc.min_sharpness)) {
    // A misfit the odometry's own drift explains still has its minimum at the offset: a
    // shift of 0.2 s either way fits clearly worse. A wrong offset, or RTK that wanders,
    // does not.
    check.suspect = true;
    std::snprintf(text, sizeof text,
                  "odometry misses its RTK by %.3f m RMS on %s epochs, %.1f× the reported σ %.3f m",
                  check.fixed_rmse_m, any_fixed ? "fixed" : "all", check.ratio,
                  check.reported_sigma_m);
    check.reason = text;
  } else if (out.clock.window_offsets_s.size() >= 3 && out.clock.spread_s > cc.max_spread_s &&
             check.ratio > cc.suspect_ratio) {
    // Windows scatter by tens of milliseconds on their own (5–60 ms measured at correct
    // offsets): their disagreement counts only beside a misfit.
    check.suspect = true;
    std::snprintf(text, sizeof text,
                  "the %zu excitation windows disagree on the clock offset by %.3f s (1.48 MAD)",
                  out.clock.window_offsets_s.size(), out.clock.spread_s);
    check.reason = text;
  }
  return check;
}

}  // namespace

SessionRtkResult alignSessionRtk(const SessionRtkInput& in, const io::EnuFrame& frame,
                                 const TimeAlignmentConfig& c, ProgressSink& progress) {
  SessionRtkResult out;
  if (in.rtk.size() < 10) {
    out.message = in.name + ": " + std::to_string(in.rtk.size()) +
                  " RTK samples: too few, the session runs LiDAR-only";
    return out;
  }
  TimeAlignmentConfig adapted = c;
  adapted.gp = gpConfigFor(c.gp, in.rtk);
  AlignmentContext x{in, adapted, {}, {}, {}, {}, false, 1.0, {}, &progress};
  auto cancelled = [&] {
    if (!progress.cancelled()) return false;
    out = {};
    out.message = in.name + ": RTK alignment cancelled";
    return true;
  };
  for (const auto& r : in.rtk) {
    const Eigen::Vector3d enu = frame.toEnu(r.position);
    x.samples.push_back({r.t_s, enu, r.sigma_h_m, r.sigma_v_m, r.fix});
    x.rtk_line.t_s.push_back(r.t_s), x.rtk_line.p.push_back(enu);
    x.rtk_fixed.push_back(r.fix == io::FixType::RtkFixed);
  }
  for (const auto& p : in.poses)
    x.odom_line.t_s.push_back(p.t_s), x.odom_line.p.push_back(p.T_world_body.translation());
  x.rtk_max_gap_s = rtkInterpolationGap(x.rtk_line);
  const auto fixed = size_t(std::count(x.rtk_fixed.begin(), x.rtk_fixed.end(), char(1)));
  x.score_fixed_only =
      fixed >= 30 && double(fixed) >= c.clock.score_fixed_min_fraction * double(x.rtk_fixed.size());
  out.samples_used = x.samples.size();
  progress.report(0.05, in.name + ": motion-excitation windows");

  const bool search = c.estimate_offset && c.clock.enabled;
  auto odom_window = motionWindow(x.odom_line, c.window);
  auto rtk_window = motionWindow(x.rtk_line, c.window);
  // Without the whole-flight search the start-up windows are the only estimate there is.
  if (!odom_window || (!rtk_window && !search)) {
    out.message = in.name + ": " +
                  (odom_window ? "RTK " + rtk_window.error().message
                               : "odometry " + odom_window.error().message);
    return out;
  }
  x.odometry_window = out.odometry_window = *odom_window;
  if (rtk_window) out.rtk_window = *rtk_window;
  progress.report(0.15, in.name + ": GP hyper-parameters");
  out.gp = fitHyperParameters(x.samples, x.c.gp);
  if (cancelled()) return out;
  std::vector<OffsetCandidate> startup;
  if (c.estimate_offset) {
    progress.report(0.3, in.name + ": DTW time offset");
    startupOffset(x, out, startup);
    if (cancelled()) return out;
    if (startup.empty() && !search) return out;  // the message says why
  }
  out.offset_s =
      c.estimate_offset ? (c.refine ? out.offset_refined_s : out.offset_dtw_s) : c.nominal_offset_s;
  out.offset_sigma_s = offsetSigma(c);
  if (search) {
    progress.report(0.5, in.name + ": clock offset over the whole flight");
    estimateOffset(x, c.clock.half_range_s, out, startup);
    if (cancelled()) return out;
  }
  progress.report(0.8, in.name + ": RTK at every scan time");
  if (!predictAndFit(x, out)) return out;
  out.check = selfCheck(x, out);
  if (cancelled()) return out;
  if (search && out.check.suspect) {
    progress.report(0.85, in.name + ": suspect, clock search widened");
    SessionRtkResult wide = out;
    estimateOffset(x, c.clock.wide_half_range_s, wide, startup);
    if (predictAndFit(x, wide)) {
      wide.check = selfCheck(x, wide);
      if (wide.check.fixed_rmse_m < out.check.fixed_rmse_m) out = std::move(wide);
    }
    out.clock.retried_wide = true;
    if (cancelled()) return out;
  }
  out.rejected = out.check.suspect && c.estimate_offset;
  if (out.rejected)
    out.message = in.name + ": RTK rejected: " + out.check.reason +
                  "; its RTK is left out of the georeference and the coarse graph";
  out.ok = true;
  progress.report(1.0, in.name + ": RTK aligned");
  return out;
}

}  // namespace umf::rtk
