#include "rtk/time_alignment.h"

#include <algorithm>
#include <cmath>
#include <functional>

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

void addTimingVariance(std::vector<GpPrediction>& predictions, double sigma_s) {
  if (sigma_s <= 0.0 || predictions.size() < 2) return;
  std::vector<Eigen::Vector3d> velocity(predictions.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < predictions.size(); ++i) {
    const size_t a = i > 0 ? i - 1 : i, b = std::min(i + 1, predictions.size() - 1);
    const double dt = predictions[b].t_s - predictions[a].t_s;
    if (dt > 0.0 && predictions[a].valid && predictions[b].valid)
      velocity[i] = (predictions[b].mean - predictions[a].mean) / dt;
  }
  for (size_t i = 0; i < predictions.size(); ++i)
    predictions[i].variance += sigma_s * sigma_s * velocity[i].cwiseAbs2();
}

double offsetSigma(const TimeAlignmentConfig& c) {
  if (!c.estimate_offset) return 0.0;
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

SessionRtkResult alignSessionRtk(const SessionRtkInput& in, const io::EnuFrame& frame,
                                 const TimeAlignmentConfig& c, ProgressSink& progress) {
  SessionRtkResult out;
  if (in.rtk.size() < 10) {
    out.message = in.name + ": " + std::to_string(in.rtk.size()) +
                  " RTK samples: too few, the session runs LiDAR-only";
    return out;
  }
  std::vector<GpSample> samples;
  TimedPositions rtk_line, odom_line;
  for (const auto& r : in.rtk) {
    const Eigen::Vector3d enu = frame.toEnu(r.position);
    samples.push_back({r.t_s, enu, r.sigma_h_m, r.sigma_v_m, r.fix});
    rtk_line.t_s.push_back(r.t_s), rtk_line.p.push_back(enu);
  }
  for (const auto& p : in.poses)
    odom_line.t_s.push_back(p.t_s), odom_line.p.push_back(p.T_world_body.translation());
  out.samples_used = samples.size();
  progress.report(0.05, in.name + ": motion-excitation windows");

  auto odom_window = motionWindow(odom_line, c.window);
  auto rtk_window = motionWindow(rtk_line, c.window);
  if (!odom_window || !rtk_window) {
    out.message = in.name + ": " +
                  (odom_window ? "RTK " + rtk_window.error().message
                               : "odometry " + odom_window.error().message);
    return out;
  }
  out.odometry_window = *odom_window, out.rtk_window = *rtk_window;
  if (c.estimate_offset) {
    progress.report(0.15, in.name + ": DTW time offset");
    MotionWindowConfig short_window = c.window;
    short_window.window_s = std::min(c.dtw_window_s, c.window.window_s);
    const auto odom_dtw = motionWindow(odom_line, short_window);
    const auto rtk_dtw = motionWindow(rtk_line, short_window);
    if (!odom_dtw || !rtk_dtw) {
      out.message = in.name + ": DTW window: " +
                    (odom_dtw ? rtk_dtw.error().message : odom_dtw.error().message);
      return out;
    }
    out.odometry_window = *odom_dtw, out.rtk_window = *rtk_dtw;
    out.dtw = dtw(odom_dtw->displacement_m, rtk_dtw->displacement_m, c.dtw);
    out.offset_dtw_s = pathOffset(out.dtw, *odom_dtw, *rtk_dtw);
  }
  progress.report(0.3, in.name + ": GP hyper-parameters");
  out.gp = fitHyperParameters(samples, c.gp);
  const auto scans = pairingScans(in.poses, *odom_window, c.hover_lead_s);
  out.offset_refined_s = out.offset_dtw_s;
  if (c.estimate_offset && c.refine) {
    progress.report(0.5, in.name + ": sub-sample offset refinement");
    // Timing information is in the speed changes: the hover-to-ramp start carries most of it,
    // and the short DTW window keeps the odometry's slow drift out of the comparison.
    MotionWindowConfig refine_window = c.window;
    refine_window.window_s = c.refine_window_s;
    const auto odom_refine = motionWindow(odom_line, refine_window);
    const auto refine_scans =
        pairingScans(in.poses, odom_refine ? *odom_refine : out.odometry_window, c.hover_lead_s);
    auto residual = [&](double offset) {
      return pairingResidual(in, samples, out.gp.hyper, refine_scans, offset, c);
    };
    // A coarse scan guards against a local minimum, then golden-section search.
    double best = out.offset_dtw_s, best_value = residual(best);
    for (double d = -c.refine_half_range_s; d <= c.refine_half_range_s + 1e-9; d += 0.02) {
      const double v = residual(out.offset_dtw_s + d);
      if (v < best_value) best_value = v, best = out.offset_dtw_s + d;
    }
    out.offset_refined_s = goldenSection(residual, best - 0.02, best + 0.02, 30);
  }
  out.offset_s =
      c.estimate_offset ? (c.refine ? out.offset_refined_s : out.offset_dtw_s) : c.nominal_offset_s;

  progress.report(0.8, in.name + ": RTK at every scan time");
  std::vector<double> queries;
  for (const auto& p : in.poses) queries.push_back(p.t_s - out.offset_s);
  out.predictions = predict(samples, out.gp.hyper, queries, c.gp);
  addTimingVariance(out.predictions, offsetSigma(c));
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<bool> fixed;
  for (size_t i : scans)
    if (out.predictions[i].valid && !out.predictions[i].in_gap) {
      src.push_back(in.poses[i].T_world_body.translation());
      dst.push_back(out.predictions[i].mean);
      // The scan is on a fixed segment when its nearest RTK sample is RTK-fixed.
      const auto window = localWindow(samples, queries[i], 1);
      bool all_fixed = !window.empty();
      for (size_t k : window) all_fixed = all_fixed && in.rtk[k].fix == io::FixType::RtkFixed;
      fixed.push_back(all_fixed);
    }
  const auto fit = rigidAlign(src, dst, c.align_mode);
  if (!fit.ok) {
    out.message =
        in.name + ": too few RTK predictions in the start-up window for the RTK-to-scene transform";
    return out;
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
  const Eigen::Matrix3d R = out.T_root_enu.linear();
  for (const auto& p : out.predictions) {
    out.mean_root.push_back(out.T_root_enu * p.mean);
    out.cov_root.push_back(R * p.variance.asDiagonal() * R.transpose());
  }
  out.ok = true;
  progress.report(1.0, in.name + ": RTK aligned");
  return out;
}

}  // namespace umf::rtk
