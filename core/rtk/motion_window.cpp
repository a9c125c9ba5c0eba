#include "rtk/motion_window.h"

#include <algorithm>
#include <cstdio>

namespace umf::rtk {

Expected<MotionWindow> motionWindow(const TimedPositions& x, const MotionWindowConfig& config) {
  const size_t n = std::min(x.t_s.size(), x.p.size());
  size_t start = n;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double dt = x.t_s[i + 1] - x.t_s[i];
    if (dt <= 0 || dt > config.max_gap_s) continue;
    if ((x.p[i + 1] - x.p[i]).norm() / dt > config.speed_threshold_mps) {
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
  // The crossing instant and position are interpolated inside the crossing interval (never
  // across a gap), so two timelines sampled at different rates share the reference point to
  // within their noise, not to within a sampling interval.
  const double dt = x.t_s[start + 1] - x.t_s[start];
  const double v0 = start > 0 && x.t_s[start] - x.t_s[start - 1] <= config.max_gap_s
                        ? (x.p[start] - x.p[start - 1]).norm() / (x.t_s[start] - x.t_s[start - 1])
                        : 0.0;
  const double v1 = (x.p[start + 1] - x.p[start]).norm() / dt;
  const double fraction =
      v1 > v0 ? std::clamp((config.speed_threshold_mps - v0) / (v1 - v0), 0.0, 1.0) : 0.0;
  MotionWindow w;
  w.t_start_s = x.t_s[start] + fraction * dt;
  w.p_start = x.p[start] + fraction * (x.p[start + 1] - x.p[start]);
  w.begin = start + 1;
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
