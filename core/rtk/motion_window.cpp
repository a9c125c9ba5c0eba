#include "rtk/motion_window.h"

#include <algorithm>
#include <cstdio>

namespace umf::rtk {

Expected<MotionWindow> motionWindow(const TimedPositions& x, const MotionWindowConfig& config) {
  const size_t n = std::min(x.t_s.size(), x.p.size());
  size_t start = n;
  // Motion starts where the speed over a short baseline exceeds the threshold: one noisy
  // sample of a 20 Hz receiver (1.5 cm) makes 0.4 m/s between neighbours, but not over 0.5 s.
  for (size_t i = 0; i + 1 < n; ++i) {
    size_t j = i + 1;
    while (j + 1 < n && x.t_s[j] - x.t_s[i] < config.speed_baseline_s &&
           x.t_s[j + 1] - x.t_s[j] <= config.max_gap_s)
      ++j;
    const double dt = x.t_s[j] - x.t_s[i];
    if (dt <= 0 || x.t_s[i + 1] - x.t_s[i] > config.max_gap_s) continue;
    if ((x.p[j] - x.p[i]).norm() / dt > config.speed_threshold_mps) {
      start = i;
      break;
    }
  }
  // The baseline looks ahead: the crossing itself is the first neighbour-to-neighbour speed
  // over the threshold from there on.
  for (size_t i = start; i + 1 < n; ++i) {
    const double dt = x.t_s[i + 1] - x.t_s[i];
    if (dt > 0 && dt <= config.max_gap_s &&
        (x.p[i + 1] - x.p[i]).norm() / dt > config.speed_threshold_mps) {
      start = i;
      break;
    }
  }
  if (start == n) {
    char text[96];
    std::snprintf(text, sizeof text,
                  "never moves faster than %.2f m/s: no motion-excitation window",
                  config.speed_threshold_mps);
    return fail(ErrorCode::BadValue, text);
  }
  // The crossing instant and position are interpolated, never across a gap: a difference
  // quotient is the speed at its interval's midpoint, so the crossing lies between two
  // midpoints; the position there is read off the samples. Two timelines sampled at
  // different rates then share the reference point to within their noise.
  auto mid = [&](size_t k) { return 0.5 * (x.t_s[k] + x.t_s[k + 1]); };
  auto speed = [&](size_t k) { return (x.p[k + 1] - x.p[k]).norm() / (x.t_s[k + 1] - x.t_s[k]); };
  double t_cross = x.t_s[start];
  if (start > 0 && x.t_s[start] - x.t_s[start - 1] <= config.max_gap_s) {
    const double v0 = speed(start - 1), v1 = speed(start);
    const double f =
        v1 > v0 ? std::clamp((config.speed_threshold_mps - v0) / (v1 - v0), 0.0, 1.0) : 0.0;
    t_cross = mid(start - 1) + f * (mid(start) - mid(start - 1));
  }
  const size_t k = t_cross < x.t_s[start] ? start - 1 : start;  // t_cross in [t_k, t_k+1]
  const double f = (t_cross - x.t_s[k]) / (x.t_s[k + 1] - x.t_s[k]);
  MotionWindow w;
  w.t_start_s = t_cross;
  w.p_start = x.p[k] + f * (x.p[k + 1] - x.p[k]);
  w.begin = k + 1;
  w.end = w.begin;
  while (w.end < n && x.t_s[w.end] <= w.t_start_s + config.window_s) ++w.end;
  if (w.end - w.begin < 5)
    return fail(ErrorCode::BadValue, "motion-excitation window has fewer than 5 samples");
  w.t_s.push_back(w.t_start_s);
  w.displacement_m.push_back(0.0);
  for (size_t i = w.begin; i < w.end; ++i) {
    w.t_s.push_back(x.t_s[i]);
    w.displacement_m.push_back((x.p[i] - w.p_start).norm());
  }
  return w;
}

}  // namespace umf::rtk
