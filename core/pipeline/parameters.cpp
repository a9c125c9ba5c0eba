#include "pipeline/parameters.h"

#include <cmath>
#include <sstream>

namespace umf::pipeline {
namespace {

// A default value as a help text shows it: "30", "0.25", "2 %" (shares).
std::string shown(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}
std::string percent(double share) {
  return shown(100.0 * share) + " %";
}

// A help text whose numbers come from the defaults: the translator sees the template with
// %1, %2, … (so a translation keeps the numbers right when a default changes).
struct Help {
  std::string text;
  std::vector<std::string> args;
  Help(const char* plain) : text(plain) {}
  Help(std::string with_placeholders, std::vector<std::string> values)
      : text(std::move(with_placeholders)), args(std::move(values)) {}
};

// `help` with %1 … %9 replaced by its arguments.
std::string filled(const Help& help) {
  std::string out;
  for (size_t i = 0; i < help.text.size(); ++i) {
    const char c = help.text[i];
    const size_t k = i + 1 < help.text.size() ? size_t(help.text[i + 1] - '1') : 99;
    if (c == '%' && k < help.args.size()) {
      out += help.args[k];
      ++i;
    } else {
      out += c;
    }
  }
  return out;
}

void setHelp(ParameterSpec& s, Help help) {
  s.help = filled(help);
  s.help_template = std::move(help.text);
  s.help_args = std::move(help.args);
}

ParameterSpec number(std::string group, std::string name, std::string label, std::string unit,
                     Help help, Stage stage, double min, double max,
                     std::function<double&(RunOptions&)> field) {
  ParameterSpec s;
  s.group = std::move(group), s.name = std::move(name), s.label = std::move(label);
  s.unit = std::move(unit), s.stage = stage;
  setHelp(s, std::move(help));
  s.min = min, s.max = max, s.number = std::move(field);
  return s;
}

ParameterSpec flag(std::string group, std::string name, std::string label, Help help, Stage stage,
                   std::function<bool&(RunOptions&)> field) {
  ParameterSpec s;
  s.group = std::move(group), s.name = std::move(name), s.label = std::move(label);
  s.stage = stage, s.flag = true, s.min = 0, s.max = 1;
  setHelp(s, std::move(help));
  s.boolean = std::move(field);
  return s;
}

ParameterSpec whole(std::string group, std::string name, std::string label, Help help, Stage stage,
                    int min, int max, std::function<int&(RunOptions&)> field) {
  ParameterSpec s = number(std::move(group), std::move(name), std::move(label), "", std::move(help),
                           stage, min, max, {});
  s.integer = true, s.whole = std::move(field);
  return s;
}

std::vector<ParameterSpec> makeSpecs() {
  using S = Stage;
  const RunOptions d;  // the defaults the help texts quote
  std::vector<ParameterSpec> specs = {
      number("scene_graph", "keyframe_distance_m", "Keyframe distance", "m",
             "A new keyframe after this much travel", S::SceneGraph, 1, 100,
             [](RunOptions& o) -> double& { return o.scene_graph.keyframes.translation_m; }),
      number("scene_graph", "keyframe_rotation_deg", "Keyframe rotation", "°",
             "… or after this much rotation", S::SceneGraph, 1, 180,
             [](RunOptions& o) -> double& { return o.scene_graph.keyframes.rotation_deg; }),
      number("scene_graph", "icp_min_fitness", "ICP minimum fitness", "",
             "Share of a submap's points that must find a plane in the other for a loop",
             S::SceneGraph, 0.05, 1,
             [](RunOptions& o) -> double& { return o.scene_graph.loops.icp.min_fitness; }),
      number("scene_graph", "icp_max_rmse_m", "ICP maximum RMSE", "m",
             "Point-to-plane RMSE a verified loop may have", S::SceneGraph, 0.01, 2,
             [](RunOptions& o) -> double& { return o.scene_graph.loops.icp.max_rmse_m; }),
      flag("scene_graph", "rtk_gate", "RTK gate on inter loops",
           {"Inter-session loops must agree with the sessions' RTK-only placement (within %1 m "
            "plus %2 of the path)",
            {shown(d.scene_graph.graph.rtk_gate_m), percent(d.scene_graph.graph.rtk_gate_rate)}},
           S::SceneGraph, [](RunOptions& o) -> bool& { return o.scene_graph.graph.rtk_gate; }),
      flag("scene_graph", "rtk_proposals", "RTK-proposed loops",
           {"Where the descriptor links two sessions by fewer than %1 loops, keyframes their "
            "RTK places within %2 m (%3 m where none are that close) are proposed as loops and "
            "verified by ICP",
            {shown(d.scene_graph.proposals.below_loops), shown(d.scene_graph.proposals.radius_m),
             shown(d.scene_graph.proposals.wide_radius_m)}},
           S::SceneGraph, [](RunOptions& o) -> bool& { return o.scene_graph.proposals.enabled; }),
      flag("scene_graph", "refine_root_frame", "Bend sessions onto each other",
           "After the rigid placement in the root frame, a pose graph of the odometry and the "
           "accepted loops (no RTK) closes the drift where the sessions meet",
           S::SceneGraph,
           [](RunOptions& o) -> bool& { return o.scene_graph.graph.refine_root_frame; }),
      number("scene_graph", "loop_max_tilt_deg", "Loop tilt limit", "°",
             "A loop may turn one level odometry frame into the other by at most this about a "
             "horizontal axis (180: off, for odometry without an IMU)",
             S::SceneGraph, 0.1, 180,
             [](RunOptions& o) -> double& { return o.scene_graph.loops.max_tilt_deg; }),
      number("scene_graph", "ransac_tolerance_m", "RANSAC tolerance", "m",
             {"Two loops agree on a session pair's transform within this (plus %1 of the path)",
              {percent(d.scene_graph.graph.ransac_tolerance_rate)}},
             S::SceneGraph, 0.1, 50,
             [](RunOptions& o) -> double& { return o.scene_graph.graph.ransac_tolerance_m; }),
      number("rtk", "speed_threshold_mps", "Motion threshold", "m/s",
             "v_th: the start-up window begins at the first speed above this", S::Rtk, 0.05, 10,
             [](RunOptions& o) -> double& { return o.rtk.window.speed_threshold_mps; }),
      number("rtk", "window_s", "Motion window", "s",
             "T: length of the start-up window (refinement and RTK-to-scene fit)", S::Rtk, 2, 300,
             [](RunOptions& o) -> double& { return o.rtk.window.window_s; }),
      number("rtk", "dtw_window_s", "DTW window", "s",
             "Seconds of motion the DTW compares (longer windows pick up odometry scale error)",
             S::Rtk, 2, 120, [](RunOptions& o) -> double& { return o.rtk.dtw_window_s; }),
      number("rtk", "refined_offset_sigma_s", "Clock offset uncertainty floor", "s",
             "Least σ of the refined clock offset (the pooled fit's own σ when larger), carried "
             "into the RTK covariance along the track (σ² v²)",
             S::Rtk, 0, 0.1, [](RunOptions& o) -> double& { return o.rtk.refined_offset_sigma_s; }),
      flag("rtk", "pooled_refinement", "Refine the offset over the whole flight",
           "The chosen clock offset refined on every RTK-fixed segment at once (similarity plus "
           "drift per segment); off: the start-up or window estimate as it is",
           S::Rtk, [](RunOptions& o) -> bool& { return o.rtk.clock.pooled_refinement; }),
      number("rtk", "max_offset_sigma_s", "Clock offset σ limit", "s",
             "A session whose clock offset σ exceeds this is flagged clock_offset_uncertain",
             S::Rtk, 0.0001, 10,
             [](RunOptions& o) -> double& { return o.rtk.clock.max_offset_sigma_s; }),
      number("rtk", "max_along_track_sigma_m", "Clock offset along-track limit", "m",
             "A session whose clock offset σ times its flying speed (90th percentile) exceeds "
             "this is flagged clock_offset_uncertain",
             S::Rtk, 0.001, 100,
             [](RunOptions& o) -> double& { return o.rtk.clock.max_along_track_sigma_m; }),
      flag("rtk", "time_alignment", "Estimate the clock offset",
           "Off: RTK is used with its raw timestamps", S::Rtk,
           [](RunOptions& o) -> bool& { return o.time_alignment; }),
      flag("rtk", "use_rtk", "Use RTK", "Off: LiDAR-only (odometry and loops)", S::Rtk,
           [](RunOptions& o) -> bool& { return o.use_rtk; }),
      number("coarse", "loop_cauchy", "Loop robust scale", "σ",
             "Cauchy loss scale of the loop factors, in whitened units", S::Coarse, 0.1, 100,
             [](RunOptions& o) -> double& { return o.coarse.loop_cauchy; }),
      number("coarse", "rtk_huber", "RTK robust scale", "σ",
             "Huber loss scale of the RTK factors, in whitened units", S::Coarse, 0.1, 100,
             [](RunOptions& o) -> double& { return o.coarse.rtk_huber; }),
      flag("coarse", "odometry_gravity_aligned", "Odometry sees gravity (IMU)",
           "On: roll and pitch between keyframes held to the tilt σ below (LIO front ends); "
           "off: they drift like yaw",
           S::Coarse, [](RunOptions& o) -> bool& { return o.coarse.odometry.gravity_aligned; }),
      number("coarse", "odometry_sigma_tilt_rad", "Odometry tilt σ", "rad",
             "Roll / pitch uncertainty between two keyframes of an IMU-aided front end", S::Coarse,
             1e-6, 0.1, [](RunOptions& o) -> double& { return o.coarse.odometry.sigma_tilt_rad; }),
      number("coarse", "odometry_sigma_gravity_rad", "Odometry gravity σ", "rad",
             "Absolute roll / pitch error of an IMU-aided front end; each keyframe keeps its up "
             "axis within it",
             S::Coarse, 1e-6, 0.5,
             [](RunOptions& o) -> double& { return o.coarse.odometry.sigma_gravity_rad; }),
      number("coarse", "rtk_fixed_correlation_s", "RTK fixed error correlation", "s",
             "RTK factors of a fixed solution within this window share one receiver error and "
             "weigh as one measurement",
             S::Coarse, 0, 60,
             [](RunOptions& o) -> double& { return o.coarse.rtk_fixed_correlation_s; }),
      number("coarse", "rtk_wander_correlation_s", "RTK float error correlation", "s",
             "How long a float / single solution's error stays correlated; its factors within "
             "this window weigh as one measurement",
             S::Coarse, 0, 600,
             [](RunOptions& o) -> double& { return o.coarse.rtk_wander_correlation_s; }),
      number("coarse", "max_unheld_error_m", "Unheld-stretch error limit", "m",
             "A stretch held by no fixed RTK and no loop is flagged when the session's odometry, "
             "measured where fixed RTK checks it, drifts more than this over such a stretch",
             S::Coarse, 0.01, 100, [](RunOptions& o) -> double& { return o.max_unheld_error_m; }),
      flag("fine", "plane_factor_per_cluster", "Plane factor per cluster",
           "On: a frame's plane factor counts every plane cluster it touches; off: one "
           "measurement per frame, as the paper writes it",
           S::Fine, [](RunOptions& o) -> bool& { return o.fine.per_cluster; }),
      number("fine", "planarity_start_m", "Planarity, first iteration", "m",
             "A voxel is a plane when sqrt(λ3) of its points is below this", S::Fine, 0.005, 1,
             [](RunOptions& o) -> double& { return o.fine.planarity_start_m; }),
      number("fine", "planarity_end_m", "Planarity, last iteration", "m",
             "The planarity test tightens down to this", S::Fine, 0.005, 1,
             [](RunOptions& o) -> double& { return o.fine.planarity_end_m; }),
      number("fine", "rtk_fixed_correlation_s", "RTK fixed correlation, fine stage", "s",
             "The fine stage's RTK factors of a fixed solution within this window weigh as one "
             "measurement; longer lets the planes set the sessions' relative alignment",
             S::Fine, 0, 600,
             [](RunOptions& o) -> double& { return o.fine.rtk_fixed_correlation_s; }),
      number("fine", "thicker_tolerance", "Thicker-step tolerance", "",
             "A fine step that makes the plane map thicker than this share is dropped and "
             "ends the stage",
             S::Fine, 0, 0.5, [](RunOptions& o) -> double& { return o.fine.thicker_tolerance; }),
      number("fine", "root_voxel_m", "Plane map voxel", "m",
             "Root voxel of the plane map (split up to twice)", S::Fine, 0.5, 20,
             [](RunOptions& o) -> double& { return o.fine.root_voxel_m; }),
      whole("fine", "backtrack_steps", "Step halvings",
            "A fine step that thickens the map is halved this many times before it is dropped",
            S::Fine, 0, 10, [](RunOptions& o) -> int& { return o.fine.backtrack_steps; }),
      whole("fine", "max_iterations", "Fine iterations", "Most re-association iterations", S::Fine,
            1, 20, [](RunOptions& o) -> int& { return o.fine.max_iterations; }),
      whole("scene_graph", "min_pair_loops", "Loops per session pair",
            "Consistent loops a session pair needs to be joined", S::SceneGraph, 1, 20,
            [](RunOptions& o) -> int& { return o.scene_graph.graph.min_pair_loops; }),
      whole("scene_graph", "keypoint_min_bins", "Keypoint height bins",
            {"Occupied %1 m height bins a BTC keypoint cell needs",
             {shown(d.scene_graph.btc.height_bin_m)}},
            S::SceneGraph, 1, 60,
            [](RunOptions& o) -> int& { return o.scene_graph.btc.summary_min; }),
      whole("scene_graph", "retrieval_neighbours", "Retrieval neighbours per triangle",
            "Nearest database triangles each query triangle votes for", S::SceneGraph, 1, 1024,
            [](RunOptions& o) -> int& { return o.scene_graph.btc.neighbours_per_triangle; }),
      whole("scene_graph", "query_triangles", "Triangles per query",
            "A query searches at most this many of its triangles, spread evenly (0: all)",
            S::SceneGraph, 0, 100000,
            [](RunOptions& o) -> int& { return o.scene_graph.btc.query_triangles; }),
  };
  return specs;
}

}  // namespace

const std::vector<ParameterSpec>& parameterSpecs() {
  static const std::vector<ParameterSpec> specs = makeSpecs();
  return specs;
}

const ParameterSpec* findParameter(const std::string& group, const std::string& name) {
  for (const auto& s : parameterSpecs())
    if (s.group == group && s.name == name) return &s;
  return nullptr;
}

double parameterValue(const ParameterSpec& spec, const RunOptions& options) {
  auto& o = const_cast<RunOptions&>(options);  // the accessors only read here
  if (spec.flag) return spec.boolean(o) ? 1.0 : 0.0;
  if (spec.integer) return double(spec.whole(o));
  return spec.number(o);
}

std::string checkParameter(const ParameterSpec& spec, double value) {
  if (!std::isfinite(value)) return spec.name + ": not a number";
  if (spec.flag) return value == 0.0 || value == 1.0 ? "" : spec.name + ": must be on or off";
  if (spec.integer && value != std::floor(value)) return spec.name + ": must be a whole number";
  if (value < spec.min || value > spec.max) {
    std::ostringstream why;
    why << spec.name << ": " << value << " is outside " << spec.min << " … " << spec.max;
    return why.str();
  }
  return {};
}

Expected<void> applyParameters(const project::Parameters& parameters, RunOptions& options) {
  for (const auto& [group, values] : parameters)
    for (const auto& [name, value] : values) {
      const ParameterSpec* spec = findParameter(group, name);
      if (!spec) return fail(ErrorCode::InvalidArgument, "unknown parameter " + group + "." + name);
      double number = 0.0;
      if (const auto* b = std::get_if<bool>(&value))
        number = *b ? 1.0 : 0.0;
      else if (const auto* d = std::get_if<double>(&value))
        number = *d;
      else
        return fail(ErrorCode::InvalidArgument, group + "." + name + ": expected a number");
      if (auto why = checkParameter(*spec, number); !why.empty())
        return fail(ErrorCode::InvalidArgument, group + "." + why);
      if (spec->flag)
        spec->boolean(options) = number != 0.0;
      else if (spec->integer)
        spec->whole(options) = int(number);
      else
        spec->number(options) = number;
    }
  return {};
}

namespace {
int indexOfSession(const std::vector<io::Session>& sessions, int id) {
  for (size_t i = 0; i < sessions.size(); ++i)
    if (sessions[i].info.id == id) return int(i);
  return -1;
}
}  // namespace

std::vector<ManualLoop> manualLoops(const project::Project& project,
                                    const std::vector<io::Session>& sessions) {
  std::vector<ManualLoop> loops;
  for (const auto& d : project.loop_decisions) {
    if (d.verdict != project::LoopVerdict::AddManual) continue;
    const int a = indexOfSession(sessions, d.session_a), b = indexOfSession(sessions, d.session_b);
    if (a < 0 || b < 0) continue;
    ManualLoop m;
    m.session_a = a, m.session_b = b, m.time_a = d.time_a, m.time_b = d.time_b;
    m.guess_T_a_b.matrix() = d.T_a_b;
    loops.push_back(m);
  }
  return loops;
}

std::vector<graph::LoopOverride> loopOverrides(const project::Project& project,
                                               const std::vector<io::Session>& sessions) {
  auto index_of = [&](int id) { return indexOfSession(sessions, id); };
  std::vector<graph::LoopOverride> overrides;
  for (const auto& d : project.loop_decisions) {
    if (d.verdict == project::LoopVerdict::AddManual) continue;
    const int a = index_of(d.session_a), b = index_of(d.session_b);
    if (a >= 0 && b >= 0)
      overrides.push_back({a, b, d.time_a, d.time_b, d.verdict == project::LoopVerdict::Accept});
  }
  return overrides;
}

io::ImportOptions importOptionsFor(const project::Project& project) {
  io::ImportOptions import;
  import.rosbag.altitude_is_msl = project.height_reference == "msl";
  import.rosbag.geoid_separation_m = project.geoid_separation_m;
  return import;
}

Expected<RunOptions> runOptionsFor(const project::Project& project,
                                   const std::vector<io::Session>& sessions) {
  RunOptions options;
  if (auto ok = applyParameters(project.parameters, options); !ok)
    return tl::unexpected(ok.error());
  options.enu_origin = project.enu_origin;
  options.loop_overrides = loopOverrides(project, sessions);
  options.manual_loops = manualLoops(project, sessions);
  for (const auto& entry : project.sessions)
    if (const int i = indexOfSession(sessions, entry.id); i >= 0) {
      if (entry.fixed) options.fixed_sessions.push_back(i);
      if (entry.force_rtk) options.forced_rtk_sessions.push_back(i);
    }
  return options;
}

}  // namespace umf::pipeline
