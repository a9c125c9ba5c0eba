#include "sim/random_survey.h"

#include <cmath>
#include <cstdio>
#include <random>

namespace umf::sim {

RandomSurvey drawRandomSurvey(uint32_t seed, int index) {
  std::mt19937 rng(seed * 7919u + uint32_t(index) * 104729u + 17u);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto chance = [&](double p) { return uniform(0, 1) < p; };
  auto pick = [&](std::initializer_list<double> values) {
    return *(values.begin() + std::uniform_int_distribution<size_t>(0, values.size() - 1)(rng));
  };
  const auto scenes = scenePresetNames();
  const std::string scene_name =
      scenes[std::uniform_int_distribution<size_t>(0, scenes.size() - 1)(rng)];
  RandomSurvey out;
  out.preset = *preset(scene_name);
  Preset& p = out.preset;
  p.name = "random-" + std::to_string(seed) + "-" + std::to_string(index);
  out.sessions = std::uniform_int_distribution<int>(2, 6)(rng);

  // A short survey (runtime): blocks of 120–200 m, 60–100 s per flight.
  SceneConfig& s = p.scene;
  s.relief_m = chance(0.3) ? uniform(0.0, 3.0) : uniform(3.0, 40.0);
  s.half_extent_m = 260.0;
  s.buildings = std::max(2, s.buildings / 3), s.trees = std::max(40, s.trees / 4);
  FlightConfig& f = p.flight;
  f.sessions = out.sessions;
  f.block_m = uniform(120, 200);
  f.block_overlap = uniform(0.25, 0.5);
  f.strip_spacing_m = uniform(45, 70);
  f.altitude_m = uniform(60, 110);
  f.speed_mps = uniform(6, 12);
  f.hover_s = chance(0.2) ? 0.0 : uniform(0.5, 20.0);
  f.max_duration_s = uniform(60, 100);
  f.scan_rate_hz = pick({5.0, 10.0});
  // Livox Avia (240 k pts/s) to Mid-360 (200 k), thinned to a twelfth for runtime (the
  // `small` preset's density): the proving ground tests the estimation, not the density.
  f.points_per_second = uniform(200000, 240000) / 12.0;
  const double style = uniform(0, 1);  // take-off style
  f.climb_m = style < 0.25 ? uniform(15, 40) : 0.0;
  f.spin_rad = style >= 0.25 && style < 0.45 ? uniform(-M_PI, M_PI) : 0.0;
  f.hover_wobble_m = chance(0.4) ? uniform(0.03, 0.25) : 0.0;
  f.airborne = style >= 0.9;
  if (f.climb_m > 0) f.hover_s = std::max(f.hover_s, f.climb_m / 3.0);  // 3 m/s climb

  RtkSimConfig& r = p.rtk;
  r.rate_hz = pick({1.0, 5.0, 10.0, 20.0});
  r.latency_jitter_s = chance(0.5) ? uniform(0.0, 0.02) : 0.0;
  r.epoch_shift_s = pick({0.0, 18.0, 37.0});  // UTC, GPS−UTC, TAI−UTC
  const double offset = uniform(-30, 30);
  r.offset_min_s = r.offset_max_s = offset;
  r.log_start_s = chance(0.5) ? uniform(-60, 0) : uniform(0, std::min(40.0, f.max_duration_s - 50));
  r.mean_fixed_s = uniform(20, 90);
  r.mean_float_s = uniform(3, 15);
  r.single_share = uniform(0, 0.4);
  r.dropouts = std::uniform_int_distribution<int>(0, 4)(rng);
  r.dropout_max_s = uniform(4, 15);

  DriftConfig& d = p.drift;
  const double drift = uniform(0.5, 4.0);
  d.yaw_bias_walk *= drift, d.xy_bias_walk *= drift, d.z_bias_walk *= drift;
  d.scale_sigma *= uniform(0.5, 2.0);

  char text[400];
  std::snprintf(text, sizeof text,
                "%s scene, relief %.0f m, %d sessions, %.0f s flights at %.0f m/s, hover %.1f s, "
                "climb %.0f m, spin %.1f rad, wobble %.2f m%s, scans %.0f Hz; RTK %.0f Hz, "
                "log start %+.0f s, jitter %.0f ms, offset %+.2f s + %.0f s, %d dropouts; drift "
                "×%.1f",
                scene_name.c_str(), s.relief_m, out.sessions, f.max_duration_s, f.speed_mps,
                f.hover_s, f.climb_m, f.spin_rad, f.hover_wobble_m,
                f.airborne ? ", airborne start" : "", f.scan_rate_hz, r.rate_hz, r.log_start_s,
                1000 * r.latency_jitter_s, offset, r.epoch_shift_s, r.dropouts, drift);
  out.description = text;
  return out;
}

}  // namespace umf::sim
