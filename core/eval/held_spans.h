#pragma once
// Where a solved trajectory is held by nothing but its own odometry, and how far off it may be
// there. A scan is "held" when something independent of the session's odometry pins it: a fixed
// RTK epoch, or a loop to another session's held scan. Between held scans the solution follows
// the odometry, so its error there is what the odometry drifts over such a stretch. That drift
// is measured on the same session where it can be checked: over held stretches of the same
// horizontal path length, the odometry anchored at one end (or both, for a gap) against the
// solution. A float RTK episode or a dropout at the end of a flight is then a figure ("up to
// 0.4 m over these 158 m"), not a silent assumption that the map is as good there as where RTK
// was fixed.
#include <cstddef>
#include <vector>

#include "common/pose.h"

namespace umf::eval {

struct UnheldSpan {
  size_t first = 0, last = 0;         ///< scan indices, inclusive
  double start_s = 0.0, end_s = 0.0;  ///< the scans' times
  /// Horizontal odometry path from the held scan before to the one after (the odometry frame's
  /// z is up: a gravity-aligned front end).
  double length_m = 0.0;
  bool bridged = false;  ///< held on both sides (else at the session's start or end)
  /// The error the solution may have inside the span: the given quantile of the odometry's
  /// error over held stretches of the same length. Negative when nothing was held to measure on.
  double predicted_error_m = -1.0;
  size_t windows = 0;  ///< held stretches the prediction was measured on
  /// No held stretch is that long: measured at `measured_length_m` and scaled by the growth with
  /// length seen there (between linear and quadratic, as drift in velocity or heading grows).
  bool extrapolated = false;
  double measured_length_m = 0.0;
};

struct HeldSpanConfig {
  double quantile = 0.75;     ///< of the held stretches' errors
  size_t min_windows = 5;     ///< held stretches needed to measure at a length
  size_t max_windows = 200;   ///< held stretches measured per length at most (evenly spread)
  double min_length_m = 1.0;  ///< shorter spans are not reported (a scan between two epochs)
};

/// `odometry` and `solved` are the session's scans (same order and size), `held` one flag per
/// scan. Spans sorted by time; an empty result when every scan is held or the sizes differ.
std::vector<UnheldSpan> unheldSpans(const Trajectory& odometry, const Trajectory& solved,
                                    const std::vector<bool>& held,
                                    const HeldSpanConfig& config = {});

}  // namespace umf::eval
