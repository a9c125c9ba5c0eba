#include "eval/held_spans.h"

#include <algorithm>
#include <cmath>

namespace umf::eval {
namespace {

// What the held stretches of a session offer to measure its odometry's drift on.
struct Stretches {
  const Trajectory& odometry;
  const Trajectory& solved;
  // Horizontal odometry path up to each scan. Drift is a matter of horizontal travel: heading,
  // the one angle gravity does not pin, turns it into position error, and a vertical climb
  // turns nothing (a take-off measured by its path length would borrow a cruise's drift).
  std::vector<double> path;
  std::vector<size_t> unheld_before;  // unheld scans before each index (prefix count)

  bool allHeld(size_t a, size_t b) const { return unheld_before[b + 1] == unheld_before[a]; }

  Eigen::Vector3d position(size_t i) const { return solved[i].T_world_body.translation(); }
  // Scan k where the odometry alone would put it, anchored at scan `anchor` of the solution.
  Eigen::Vector3d fromAnchor(size_t anchor, size_t k) const {
    const Eigen::Isometry3d T = solved[anchor].T_world_body *
                                odometry[anchor].T_world_body.inverse() * odometry[k].T_world_body;
    return T.translation();
  }
  // The odometry anchored at a held scan, run over [a, b]: its error at the far end (one side
  // held), or, for a gap held on both sides, its largest error after the mismatch at b is
  // spread linearly over the stretch (as the solve spreads it).
  double error(size_t a, size_t b, bool bridged, bool anchor_at_end) const {
    if (!bridged) {
      const size_t anchor = anchor_at_end ? b : a, far = anchor_at_end ? a : b;
      return (fromAnchor(anchor, far) - position(far)).norm();
    }
    const Eigen::Vector3d mismatch = fromAnchor(a, b) - position(b);
    double worst = 0.0;
    for (size_t k = a; k <= b; ++k) {
      const double share = double(k - a) / double(std::max<size_t>(1, b - a));
      worst = std::max(worst, (fromAnchor(a, k) - position(k) - share * mismatch).norm());
    }
    return worst;
  }
  // The errors over held stretches of path length `length`, at most `max_windows` of them.
  std::vector<double> errorsAt(double length, bool bridged, bool anchor_at_end,
                               size_t max_windows) const {
    std::vector<double> errors;
    const size_t n = path.size();
    const size_t step = std::max<size_t>(1, n / std::max<size_t>(1, max_windows));
    for (size_t a = 0; a < n; a += step) {
      const auto end = std::lower_bound(path.begin() + long(a), path.end(), path[a] + length);
      if (end == path.end()) break;
      const size_t b = size_t(end - path.begin());
      if (b > a && allHeld(a, b)) errors.push_back(error(a, b, bridged, anchor_at_end));
    }
    return errors;
  }
};

double quantileOf(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * double(values.size() - 1);
  const size_t lo = size_t(std::floor(pos)), hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - double(lo)) * (values[hi] - values[lo]);
}

// The span's predicted error: measured at its own length when the held stretches allow it,
// else at the longest length they allow, scaled up by the growth seen between half that
// length and it (an exponent between 1 and 2).
void predict(const Stretches& held, UnheldSpan& span, bool anchor_at_end,
             const HeldSpanConfig& config) {
  for (double length = span.length_m; length >= config.min_length_m; length *= 0.5) {
    const auto errors = held.errorsAt(length, span.bridged, anchor_at_end, config.max_windows);
    if (errors.size() < config.min_windows) continue;
    const double at_length = quantileOf(errors, config.quantile);
    span.windows = errors.size();
    span.measured_length_m = length;
    if (length == span.length_m) {
      span.predicted_error_m = at_length;
      return;
    }
    const auto half = held.errorsAt(0.5 * length, span.bridged, anchor_at_end, config.max_windows);
    double exponent = 1.0;
    if (half.size() >= config.min_windows) {
      const double at_half = quantileOf(half, config.quantile);
      if (at_half > 0.0 && at_length > at_half)
        exponent = std::clamp(std::log2(at_length / at_half), 1.0, 2.0);
    }
    span.extrapolated = true;
    span.predicted_error_m = at_length * std::pow(span.length_m / length, exponent);
    return;
  }
}

}  // namespace

std::vector<UnheldSpan> unheldSpans(const Trajectory& odometry, const Trajectory& solved,
                                    const std::vector<bool>& held, const HeldSpanConfig& config) {
  const size_t n = odometry.size();
  if (n == 0 || solved.size() != n || held.size() != n) return {};
  Stretches stretches{odometry, solved, std::vector<double>(n, 0.0), std::vector<size_t>(n + 1, 0)};
  for (size_t i = 0; i < n; ++i) {
    if (i > 0)
      stretches.path[i] = stretches.path[i - 1] + (odometry[i].T_world_body.translation() -
                                                   odometry[i - 1].T_world_body.translation())
                                                      .head<2>()
                                                      .norm();
    stretches.unheld_before[i + 1] = stretches.unheld_before[i] + (held[i] ? 0 : 1);
  }
  std::vector<UnheldSpan> spans;
  for (size_t i = 0; i < n;) {
    if (held[i]) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j + 1 < n && !held[j + 1]) ++j;
    UnheldSpan span;
    span.first = i, span.last = j;
    span.start_s = odometry[i].t_s, span.end_s = odometry[j].t_s;
    const bool held_before = i > 0, held_after = j + 1 < n;
    span.bridged = held_before && held_after;
    span.length_m =
        stretches.path[held_after ? j + 1 : j] - stretches.path[held_before ? i - 1 : i];
    if (span.length_m >= config.min_length_m && (held_before || held_after))
      predict(stretches, span, /*anchor_at_end=*/!held_before, config);
    if (span.length_m >= config.min_length_m) spans.push_back(span);
    i = j + 1;
  }
  return spans;
}

}  // namespace umf::eval
