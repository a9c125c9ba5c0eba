#pragma once
// Motion-excitation window: where a timeline first moves faster than a threshold, a window
// of fixed length from there, and each sample's displacement from the window's first
// position. Each timeline keeps its own timestamps; nothing is interpolated across gaps.
#include <Eigen/Core>
#include <vector>

#include "common/error.h"

namespace umf::rtk {

struct TimedPositions {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> p;
};

struct MotionWindowConfig {
  double speed_threshold_mps = 0.5;  ///< v_th: motion starts at the first speed above it
  double window_s = 10.0;            ///< T: window length from the motion start
  double max_gap_s = 1.0;            ///< sample pairs farther apart give no speed (dropouts)
  double speed_baseline_s = 0.5;     ///< the speed is measured over at least this long
  bool operator==(const MotionWindowConfig&) const = default;
};

struct MotionWindow {
  double t_start_s = 0.0;  ///< interpolated instant the speed crosses v_th
  Eigen::Vector3d p_start = Eigen::Vector3d::Zero();  ///< interpolated position then
  size_t begin = 0, end = 0;           ///< input samples [begin, end) after the crossing
  std::vector<double> t_s;             ///< t_start_s, then the samples' own timestamps
  std::vector<double> displacement_m;  ///< 0, then |p_i − p_start|
};

/// Fails when the timeline never exceeds the threshold or the window has under 5 samples.
Expected<MotionWindow> motionWindow(const TimedPositions& timeline,
                                    const MotionWindowConfig& config);

}  // namespace umf::rtk
