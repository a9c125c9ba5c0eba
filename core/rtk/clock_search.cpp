#include "rtk/clock_search.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/rigid_align.h"

namespace umf::rtk {
namespace {

// The three frame-invariant features of a profile sample: horizontal speed, vertical speed and
// lateral (turning) acceleration, from the velocities one second apart around it.
bool features(const MotionProfile& m, size_t k, size_t step, Eigen::Vector3d& f) {
  if (k < step || k + step >= m.size() || !m.valid[k] || !m.valid[k - step] || !m.valid[k + step])
    return false;
  const Eigen::Vector3d& v = m.velocity[k];
  const Eigen::Vector2d a =
      (m.velocity[k + step] - m.velocity[k - step]).head<2>() / (2.0 * double(step) * m.grid_s);
  const double speed = v.head<2>().norm();
  const double lateral = speed > 0.5 ? (v.x() * a.y() - v.y() * a.x()) / speed : 0.0;
  f = {speed, v.z(), lateral};
  return true;
}

struct FeatureSeries {
  std::vector<Eigen::Vector3d> f;
  std::vector<char> valid;
};

// Features standardised per axis; an axis that hardly varies (a level flight's vertical
// speed) is zeroed instead of blowing its noise up to unit variance.
FeatureSeries standardisedFeatures(const MotionProfile& m) {
  const size_t step = std::max<size_t>(1, size_t(std::lround(0.5 / m.grid_s)));
  FeatureSeries s;
  s.f.assign(m.size(), Eigen::Vector3d::Zero());
  s.valid.assign(m.size(), 0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  double n = 0.0;
  for (size_t k = 0; k < m.size(); ++k)
    if (features(m, k, step, s.f[k])) {
      s.valid[k] = 1, n += 1.0;
      sum += s.f[k], sum2 += s.f[k].cwiseAbs2();
    }
  if (n < 2) return s;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sd = (sum2 / n - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d min_sd(0.3, 0.2, 0.2);  // m/s, m/s, m/s²
  for (size_t k = 0; k < m.size(); ++k)
    for (int a = 0; a < 3; ++a) s.f[k][a] = sd[a] > min_sd[a] ? (s.f[k][a] - mean[a]) / sd[a] : 0.0;
  return s;
}

}  // namespace

bool positionAt(const TimedPositions& line, double t, double max_gap_s, Eigen::Vector3d& p) {
  const auto it = std::lower_bound(line.t_s.begin(), line.t_s.end(), t);
  if (it == line.t_s.end()) return false;
  const size_t b = size_t(it - line.t_s.begin());
  if (line.t_s[b] == t) return p = line.p[b], true;
  if (b == 0) return false;
  const double t0 = line.t_s[b - 1], t1 = line.t_s[b];
  if (t1 - t0 > max_gap_s || t1 <= t0) return false;
  const double f = (t - t0) / (t1 - t0);
  p = line.p[b - 1] + f * (line.p[b] - line.p[b - 1]);
  return true;
}

MotionProfile motionProfile(const TimedPositions& line, double grid_s, double max_gap_s) {
  MotionProfile m;
  m.grid_s = grid_s;
  if (line.t_s.size() < 3 || grid_s <= 0.0) return m;
  m.t0_s = line.t_s.front();
  const double duration = line.t_s.back() - m.t0_s;
  const size_t n = size_t(std::floor(duration / grid_s)) + 1;
  // Central differences over ±0.5 s: a single noisy sample of a hover cannot make a speed.
  const double h = 0.5;
  m.velocity.assign(n, Eigen::Vector3d::Zero());
  m.valid.assign(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const double t = m.t0_s + double(k) * grid_s;
    Eigen::Vector3d a, b;
    if (positionAt(line, t - h, max_gap_s, a) && positionAt(line, t + h, max_gap_s, b))
      m.velocity[k] = (b - a) / (2.0 * h), m.valid[k] = 1;
  }
  return m;
}

std::vector<OffsetCandidate> correlationPeaks(const MotionProfile& odometry,
                                              const MotionProfile& rtk, double centre_s,
                                              double half_range_s, int max_peaks) {
  const FeatureSeries o = standardisedFeatures(odometry), r = standardisedFeatures(rtk);
  const double grid = odometry.grid_s;
  const int lags = int(std::floor(half_range_s / grid));
  std::vector<double> score(size_t(2 * lags + 1), -1.0);
  // At least 30 s of common motion, or half of what the RTK log holds when it is shorter.
  size_t rtk_valid = 0;
  for (char v : r.valid) rtk_valid += v != 0;
  const size_t min_pairs =
      std::min(size_t(30.0 / grid), size_t(0.5 * double(rtk_valid) * rtk.grid_s / grid));
  for (int l = -lags; l <= lags; ++l) {
    const double offset = centre_s + l * grid;
    // Odometry sample k at t is compared with the RTK profile at t − offset.
    const double shift = (odometry.t0_s - offset - rtk.t0_s) / rtk.grid_s;
    double dot = 0.0, norm_o = 0.0, norm_r = 0.0;
    size_t pairs = 0;
    for (size_t k = 0; k < o.f.size(); ++k) {
      if (!o.valid[k]) continue;
      const long j = std::lround(double(k) * grid / rtk.grid_s + shift);
      if (j < 0 || size_t(j) >= r.f.size() || !r.valid[size_t(j)]) continue;
      dot += o.f[k].dot(r.f[size_t(j)]);
      norm_o += o.f[k].squaredNorm(), norm_r += r.f[size_t(j)].squaredNorm();
      ++pairs;
    }
    if (pairs >= min_pairs && norm_o > 0 && norm_r > 0)
      score[size_t(l + lags)] = dot / std::sqrt(norm_o * norm_r);
  }
  std::vector<OffsetCandidate> peaks;
  for (size_t i = 1; i + 1 < score.size(); ++i)
    if (score[i] > 0.0 && score[i] >= score[i - 1] && score[i] >= score[i + 1])
      peaks.push_back({"correlation", centre_s + (double(i) - lags) * grid, score[i], 0.0});
  std::sort(peaks.begin(), peaks.end(),
            [](const auto& a, const auto& b) { return a.correlation > b.correlation; });
  std::vector<OffsetCandidate> kept;
  for (const auto& p : peaks) {
    bool near = false;
    for (const auto& k : kept) near = near || std::abs(k.offset_s - p.offset_s) < 2.0;
    if (!near) kept.push_back(p);
    if (int(kept.size()) >= max_peaks) break;
  }
  return kept;
}

std::vector<double> excitationCentres(const MotionProfile& m, double min_jerk_mps2, double window_s,
                                      int max_windows) {
  // Acceleration over half a second before and after each sample: its change peaks where a
  // turn or a speed change begins or ends, the instants a clock offset cannot hide at (inside
  // a steady turn an offset is a rotation about the turn's centre).
  const size_t step = std::max<size_t>(1, size_t(std::lround(0.25 / m.grid_s)));
  std::vector<std::pair<double, size_t>> jerk;  // (|Δa| over 1 s, sample)
  for (size_t k = 2 * step; k + 2 * step < m.size(); ++k) {
    bool ok = true;
    for (size_t d : {k - 2 * step, k, k + 2 * step}) ok = ok && m.valid[d];
    if (!ok) continue;
    const Eigen::Vector3d a0 = (m.velocity[k] - m.velocity[k - 2 * step]) / (2.0 * step * m.grid_s);
    const Eigen::Vector3d a1 = (m.velocity[k + 2 * step] - m.velocity[k]) / (2.0 * step * m.grid_s);
    const double j = (a1 - a0).norm();
    if (j >= min_jerk_mps2) jerk.push_back({j, k});
  }
  std::sort(jerk.begin(), jerk.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> centres;
  for (const auto& [j, k] : jerk) {
    const double t = m.t0_s + double(k) * m.grid_s;
    bool near = false;
    for (double c : centres) near = near || std::abs(c - t) < window_s;
    if (!near) centres.push_back(t);
    if (int(centres.size()) >= max_windows) break;
  }
  std::sort(centres.begin(), centres.end());
  return centres;
}

LocalFit localFit(const std::vector<double>& t_s, const std::vector<Eigen::Vector3d>& src,
                  const std::vector<Eigen::Vector3d>& dst, const std::vector<char>& fixed,
                  double segment_s) {
  LocalFit out;
  std::vector<double> segment_rmse;
  double fixed_sum = 0.0;
  size_t begin = 0;
  while (begin < t_s.size()) {
    size_t end = begin;
    while (end < t_s.size() && t_s[end] < t_s[begin] + segment_s) ++end;
    if (end - begin >= 8) {
      const std::vector<Eigen::Vector3d> s(src.begin() + long(begin), src.begin() + long(end));
      const std::vector<Eigen::Vector3d> d(dst.begin() + long(begin), dst.begin() + long(end));
      const auto residuals = similarityResiduals(s, d);
      double sum = 0.0;
      for (size_t i = 0; i < residuals.size(); ++i) {
        sum += residuals[i] * residuals[i];
        if (fixed[begin + i]) fixed_sum += residuals[i] * residuals[i], ++out.fixed_pairs;
      }
      segment_rmse.push_back(std::sqrt(sum / double(residuals.size())));
      out.pairs += residuals.size();
    }
    begin = end;
  }
  out.segments = segment_rmse.size();
  if (segment_rmse.empty()) {
    out.score_m = std::numeric_limits<double>::infinity();
    return out;
  }
  // The mean over segments without the worst tenth (a float episode, a dropout's edge): a
  // plain median would land on a straight line, where an offset is only a shift along it.
  std::sort(segment_rmse.begin(), segment_rmse.end());
  const size_t keep = std::max<size_t>(1, segment_rmse.size() - segment_rmse.size() / 10);
  double sum = 0.0;
  for (size_t i = 0; i < keep; ++i) sum += segment_rmse[i];
  out.score_m = sum / double(keep);
  out.fixed_rmse_m = out.fixed_pairs ? std::sqrt(fixed_sum / double(out.fixed_pairs)) : 0.0;
  return out;
}

LocalFit interpolatedFit(const TimedPositions& odometry, const TimedPositions& rtk,
                         const std::vector<char>& rtk_fixed, double offset_s, double segment_s,
                         double max_gap_s, double spacing_s, bool fixed_only) {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> src, dst;
  std::vector<char> fixed;
  double last = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < odometry.t_s.size(); ++i) {
    if (odometry.t_s[i] < last + spacing_s) continue;
    const double t_rtk = odometry.t_s[i] - offset_s;
    Eigen::Vector3d p;
    if (!positionAt(rtk, t_rtk, max_gap_s, p)) continue;
    last = odometry.t_s[i];
    const size_t j =
        size_t(std::lower_bound(rtk.t_s.begin(), rtk.t_s.end(), t_rtk) - rtk.t_s.begin());
    const bool is_fixed = j < rtk_fixed.size() && rtk_fixed[j] && (j == 0 || rtk_fixed[j - 1]);
    if (fixed_only && !is_fixed) continue;
    t.push_back(odometry.t_s[i]), src.push_back(odometry.p[i]), dst.push_back(p);
    fixed.push_back(is_fixed);
  }
  return localFit(t, src, dst, fixed, segment_s);
}

void robustSpread(std::vector<double> values, double& median, double& spread) {
  median = spread = 0.0;
  if (values.empty()) return;
  auto mid = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  median = mid(values);
  for (double& v : values) v = std::abs(v - median);
  spread = 1.4826 * mid(values);
}

double driftFreeSquares(const std::vector<Eigen::Vector3d>& src,
                        const std::vector<Eigen::Vector3d>& dst, const std::vector<double>& t_s,
                        int drift_degree) {
  const long n = long(src.size());
  if (n < 4 || dst.size() != src.size() || t_s.size() != src.size()) return 0.0;
  Eigen::Matrix3Xd S(3, n), D(3, n);
  Eigen::VectorXd tau(n);
  for (long i = 0; i < n; ++i) S.col(i) = src[size_t(i)], D.col(i) = dst[size_t(i)];
  for (long i = 0; i < n; ++i) tau[i] = t_s[size_t(i)];
  // Variable projection: the translation and the drift polynomial enter linearly, so both
  // point sets lose their components along [1, τ, τ², …] and the rotation and scale come from
  // what is left in closed form (the similarity fit of the projected sets is the exact
  // minimiser). The basis is made orthonormal by Gram–Schmidt.
  tau.array() -= tau.mean();
  std::vector<Eigen::VectorXd> basis;
  Eigen::VectorXd power = Eigen::VectorXd::Ones(n);
  for (int k = 0; k <= std::max(0, drift_degree); ++k) {
    Eigen::VectorXd b = power;
    for (const auto& q : basis) b -= q.dot(b) * q;
    if (b.norm() > 1e-9) basis.push_back(b / b.norm());
    power = power.cwiseProduct(tau);
  }
  auto project = [&](Eigen::Matrix3Xd& M) {
    for (const auto& q : basis) M -= (M * q) * q.transpose();
  };
  project(S), project(D);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(D * S.transpose(),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign(1.0, 1.0, 1.0);
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) sign.z() = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
  const double spread = S.squaredNorm();
  // The odometry's scale error is a few per cent; a free scale would shrink a segment whose
  // motion the projection left nearly empty (a straight line at constant speed).
  const double scale =
      spread > 1e-12 ? std::clamp(svd.singularValues().dot(sign) / spread, 0.9, 1.1) : 1.0;
  return (D - scale * R * S).squaredNorm();
}

}  // namespace umf::rtk
