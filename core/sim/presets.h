#pragma once
// Named simulator presets: the paper's eight scene types, `small` (seconds, for unit tests)
// and `demo` (the README's built-in demo project).
#include <string>
#include <vector>

#include "common/error.h"
#include "sim/scene.h"

namespace umf::sim {

struct FlightConfig {
  int sessions = 4;           ///< partially overlapping flight sessions
  double altitude_m = 100.0;  ///< above the highest ground of the area
  double speed_mps = 10.0;
  double strip_spacing_m = 60.0;  ///< lawn-mower line spacing
  double block_m = 300.0;         ///< side of each session's square block
  double block_overlap = 0.35;    ///< overlap fraction between neighbouring blocks
  double hover_s = 3.0;           ///< hover before the start-up motion
  double max_duration_s = 600.0;  ///< a session's flight is cut at this duration
  double scan_rate_hz = 10.0;
  double points_per_second = 240000.0;  ///< Livox Avia: about 240 k points/s
  double rtk_rate_hz = 5.0;
  // Take-off style (see FlightPlan): climb, spin on the spot, gust wobble, airborne start.
  double climb_m = 0.0, spin_rad = 0.0, hover_wobble_m = 0.0;
  bool airborne = false;
};

/// How the front-end odometry drifts (LIO-like: grows with distance and time).
struct DriftConfig {
  double yaw_bias_walk = 5e-5;   ///< yaw-rate bias random walk, rad/s per sqrt(s), while moving
  double scale_sigma = 0.002;    ///< 1-sigma odometry scale error
  double xy_bias_walk = 1.5e-4;  ///< horizontal velocity-bias random walk, (m/m) per sqrt(m)
  double z_bias_walk = 1e-4;     ///< vertical velocity-bias random walk, (m/m) per sqrt(m)
  double jitter_m = 0.005;       ///< per-scan registration noise that does not accumulate
  double tilt_amplitude_rad = 0.0015;  ///< slow roll / pitch error amplitude
};

/// The RTK receiver: rate, fix episodes, dropouts and the clock offset.
struct RtkSimConfig {
  double rate_hz = 5.0;
  double mean_fixed_s = 60.0, mean_float_s = 8.0, mean_single_s = 3.0;
  double single_share = 0.2;  ///< share of losses of fix that fall to single
  int dropouts = 2;           ///< gaps inside the flight (plus one at each end)
  double dropout_min_s = 3.0, dropout_max_s = 10.0;
  double offset_min_s = 0.05, offset_max_s = 0.5;  ///< constant clock offset range
  double epoch_shift_s = 18.0;                     ///< GNSS clock epoch minus the LiDAR clock epoch
  /// When the receiver log starts, seconds after the LiDAR log starts (negative: before).
  double log_start_s = 0.0;
  double latency_jitter_s = 0.0;  ///< σ of each time tag's error (message latency)
};

struct Preset {
  std::string name;
  std::string character;  ///< one line on what makes this scene hard
  SceneConfig scene;
  FlightConfig flight;
  DriftConfig drift;
  RtkSimConfig rtk;
  double origin_lat_deg = 22.5431, origin_lon_deg = 113.9365, origin_alt_m = 35.0;
};

/// Every preset name, in the order the ablation reports them.
std::vector<std::string> presetNames();
/// The eight scene presets of the paper (no `small`, `demo`).
std::vector<std::string> scenePresetNames();
/// Presets for benchmarks, not in presetNames() (the ablation's "all" would take hours):
/// `survey`, a four-flight job at a real survey's density (115 M points).
std::vector<std::string> benchmarkPresetNames();
Expected<Preset> preset(const std::string& name);

/// The preset with K× longer flights over a K× larger area at the same point density, scene
/// density and flying height: block sides, the scene's extent and the flight's duration cap
/// grow by √K and K, object counts by K. K ≤ 0 or not finite is an error.
Expected<Preset> scaledPreset(Preset preset, double k);

}  // namespace umf::sim
