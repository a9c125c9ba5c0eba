#include "sim/presets.h"

#include <cmath>
#include <cstdio>

namespace umf::sim {
namespace {

Preset base(const std::string& name, const std::string& character) {
  Preset p;
  p.name = name;
  p.character = character;
  return p;
}

}  // namespace

std::vector<std::string> scenePresetNames() {
  return {"riverside", "forest", "factory",    "farmland",
          "airfield",  "island", "rural-town", "valley"};
}

std::vector<std::string> presetNames() {
  auto names = scenePresetNames();
  names.insert(names.begin(), {"small", "demo"});
  return names;
}

std::vector<std::string> benchmarkPresetNames() {
  return {"survey"};
}

Expected<Preset> scaledPreset(Preset p, double k) {
  if (!std::isfinite(k) || k <= 0.0 || k > 64.0)
    return fail(ErrorCode::InvalidArgument,
                "scale factor must be in (0, 64], got " + std::to_string(k));
  const double side = std::sqrt(k);
  p.scene.half_extent_m *= side;
  p.scene.relief_wavelength_m *= side;
  p.flight.block_m *= side;
  p.flight.max_duration_s *= k;
  auto count = [k](int n) { return int(std::lround(double(n) * k)); };
  SceneConfig& s = p.scene;
  s.buildings = count(s.buildings), s.trees = count(s.trees), s.cars = count(s.cars);
  s.poles = count(s.poles), s.roads = std::max(1, int(std::lround(double(s.roads) * side)));
  if (k != 1.0) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "-x%g", k);
    p.name += suffix;
  }
  return p;
}

Expected<Preset> preset(const std::string& name) {
  Preset p = base(name, "");
  SceneConfig& s = p.scene;
  FlightConfig& f = p.flight;
  if (name == "small") {
    p.character = "tiny mixed scene that simulates in seconds, for unit tests";
    s.half_extent_m = 160, s.buildings = 12, s.trees = 150, s.roads = 2, s.cars = 10, s.poles = 8;
    f.altitude_m = 80, f.block_m = 120, f.strip_spacing_m = 60, f.max_duration_s = 60;
    f.points_per_second = 40000, f.speed_mps = 8;
    p.rtk.dropouts = 1;
  } else if (name == "demo") {
    p.character = "small town by a river: the README's built-in demo project";
    s.half_extent_m = 250, s.buildings = 25, s.trees = 400, s.river_width_m = 25;
    f.altitude_m = 90, f.block_m = 200, f.strip_spacing_m = 60, f.max_duration_s = 70;
    f.points_per_second = 60000;
  } else if (name == "riverside") {
    p.character = "a wide river with no returns splits the area; embankment buildings";
    s.river_width_m = 60, s.buildings = 25, s.trees = 500;
  } else if (name == "forest") {
    p.character = "dense volumetric vegetation, almost no planes";
    s.buildings = 2, s.trees = 4000, s.tree_cluster_m = 120, s.roads = 1, s.cars = 2, s.poles = 0;
    s.relief_m = 15;
  } else if (name == "factory") {
    p.character = "large flat-roofed halls: strong man-made planes";
    s.buildings = 20, s.building_min_m = 30, s.building_max_m = 80, s.gable_fraction = 0.1;
    s.trees = 150, s.cars = 80, s.poles = 60, s.relief_m = 3;
  } else if (name == "farmland") {
    p.character = "flat fields: weak texture, few features";
    s.buildings = 4, s.trees = 120, s.relief_m = 2, s.roughness = 0.3, s.cars = 4, s.poles = 10;
  } else if (name == "airfield") {
    p.character = "a runway and hangars on flat open ground";
    s.buildings = 6, s.building_min_m = 40, s.building_max_m = 70, s.trees = 60, s.roads = 1;
    s.relief_m = 1.5, s.roughness = 0.3, s.cars = 15;
  } else if (name == "island") {
    p.character = "land surrounded by sea: returns only near the centre";
    s.island_radius_m = 240, s.buildings = 12, s.trees = 700, s.relief_m = 20;
  } else if (name == "rural-town") {
    p.character = "gabled houses, gardens and trees";
    s.buildings = 60, s.building_min_m = 8, s.building_max_m = 20, s.gable_fraction = 0.8;
    s.trees = 800;
  } else if (name == "valley") {
    p.character = "strong relief: steep slopes on both sides";
    s.relief_m = 60, s.relief_wavelength_m = 400, s.roughness = 0.55, s.buildings = 8;
    s.trees = 1500;
  } else if (name == "survey") {
    // An independent survey's size: four flights of 4 min at 5 Hz, 24 k points per scan
    // (Livox Avia density), 4 800 scans and 115 M points together.
    p.character = "survey density: 4 flights x 4 min, 24 k points per 5 Hz scan, 115 M points";
    s.half_extent_m = 420, s.buildings = 70, s.trees = 1500, s.roads = 4, s.cars = 60;
    s.poles = 40, s.relief_m = 8;
    f.altitude_m = 90, f.block_m = 440, f.strip_spacing_m = 70, f.speed_mps = 10;
    f.max_duration_s = 240, f.scan_rate_hz = 5, f.points_per_second = 120000;
  } else {
    std::string known;
    for (const auto& n : presetNames()) known.append(known.empty() ? "" : ", ").append(n);
    for (const auto& n : benchmarkPresetNames()) known.append(", ").append(n);
    return fail(ErrorCode::InvalidArgument, "unknown preset '" + name + "' (known: " + known + ")");
  }
  if (name != "small" && name != "demo" &&
      name != "survey")  // scene presets: 12 k points per scan, 150 s
    f.points_per_second = 120000, f.max_duration_s = 150;
  if (name == "forest" || name == "valley") p.rtk.mean_fixed_s = 30, p.rtk.mean_float_s = 12;
  return p;
}

}  // namespace umf::sim
