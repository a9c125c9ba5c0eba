#include "pipeline/run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "export/trajectory_export.h"
#include "io/tum.h"
#include "rtk/rigid_align.h"

namespace umf::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A sub-range [from, to) of the overall progress.
ProgressSink subProgress(ProgressSink& parent, double from, double to) {
  return ProgressSink([&parent, from, to](double f, const std::string& m) {
    parent.report(from + (to - from) * f, m);
  });
}

// One rigid ENU <- root transform for a scene from every RTK-aligned session's scans.
bool sceneGeoreference(const std::vector<int>& members, const std::vector<Trajectory>& root_poses,
                       const std::vector<rtk::SessionRtkResult>& rtk, Eigen::Isometry3d& T_enu_root,
                       double& rmse) {
  std::vector<Eigen::Vector3d> src, dst;
  for (int s : members) {
    if (!rtk[size_t(s)].ok) continue;
    const auto& pred = rtk[size_t(s)].predictions;
    for (size_t i = 0; i < pred.size(); i += 2)
      if (pred[i].valid && !pred[i].in_gap)
        src.push_back(root_poses[size_t(s)][i].T_world_body.translation()),
            dst.push_back(pred[i].mean);
  }
  const auto fit = rtk::rigidAlign(src, dst, rtk::AlignMode::Auto);
  if (!fit.ok) return false;
  T_enu_root = fit.T_dst_src, rmse = fit.rmse_m;
  return true;
}

optim::Problem sceneProblem(const std::vector<io::Session>& sessions, const RunResult& r,
                            const SceneOutcome& scene, bool use_rtk,
                            std::vector<size_t>& keyframes_out) {
  optim::Problem problem;
  const auto& set = r.scene_graph.keyframes;
  std::map<size_t, size_t> local;  // global keyframe -> problem keyframe
  for (int s : scene.sessions) {
    optim::Track track;
    track.session = s;
    track.odometry = &sessions[size_t(s)].poses;
    for (size_t g : set.by_session[size_t(s)]) {
      const auto& kf = set.keyframes[g];
      local[g] = problem.keyframe_poses.size();
      track.keyframe_scans.push_back(kf.scan);
      track.keyframes.push_back(problem.keyframe_poses.size());
      problem.keyframe_poses.push_back(r.initial_poses[size_t(s)][kf.scan].T_world_body);
      keyframes_out.push_back(g);
      optim::FramePoints frame;
      frame.points = &kf.cloud;
      frame.T_body_cloud = (kf.T_odom_body.inverse() * kf.T_odom_submap).cast<float>();
      problem.frames.push_back(frame);
    }
    const auto& a = r.rtk[size_t(s)];
    if (use_rtk && scene.georeferenced && a.ok)
      for (size_t i = 0; i < a.predictions.size(); ++i)
        if (a.predictions[i].valid)
          track.rtk.push_back({i, a.predictions[i].mean, a.predictions[i].variance.asDiagonal()});
    problem.tracks.push_back(std::move(track));
  }
  for (const auto& loop : r.scene_graph.loops) {
    if (!loop.accepted) continue;
    const auto ia = local.find(loop.kf_a), ib = local.find(loop.kf_b);
    if (ia == local.end() || ib == local.end()) continue;
    problem.loops.push_back({ia->second, ib->second, loop.T_a_b, loop.information});
  }
  return problem;
}

void applyScenePoses(const optim::Problem& problem, const std::vector<Eigen::Isometry3d>& kf_poses,
                     std::vector<Trajectory>& poses) {
  for (const auto& track : problem.tracks)
    poses[size_t(track.session)] = optim::correctedScanPoses(track, kf_poses);
}

}  // namespace

Expected<Stage> parseStage(const std::string& name) {
  for (Stage s :
       {Stage::Import, Stage::SceneGraph, Stage::Rtk, Stage::Coarse, Stage::Fine, Stage::Export})
    if (name == stageName(s)) return s;
  return fail(ErrorCode::InvalidArgument,
              "unknown stage '" + name + "' (import, scene_graph, rtk, coarse, fine, export)");
}

const char* stageName(Stage s) {
  switch (s) {
    case Stage::Import:
      return "import";
    case Stage::SceneGraph:
      return "scene_graph";
    case Stage::Rtk:
      return "rtk";
    case Stage::Coarse:
      return "coarse";
    case Stage::Fine:
      return "fine";
    case Stage::Export:
      return "export";
  }
  return "?";
}

Expected<RunResult> runPipeline(const std::vector<io::Session>& sessions, const RunOptions& o,
                                ProgressSink& progress) {
  RunResult r;
  if (sessions.empty()) return fail(ErrorCode::InvalidArgument, "no sessions to process");
  const auto origin = o.enu_origin ? o.enu_origin : io::defaultProjectOrigin(sessions);
  r.has_origin = origin.has_value();
  r.origin = origin.value_or(io::Geodetic{0, 0, 0});
  if (!r.has_origin)
    r.warnings.push_back("no RTK fix and no enu_origin in any session: nothing is georeferenced");
  const io::EnuFrame frame(r.origin);
  for (const auto& s : sessions) {
    r.initial_poses.push_back(s.poses);
    for (const auto& w : s.warnings) r.warnings.push_back(w);
  }
  r.poses = r.coarse_poses = r.initial_poses;
  r.rtk.resize(sessions.size());
  if (o.until == Stage::Import) return r;

  // 1. Scene graph.
  auto t0 = Clock::now();
  auto sg_progress = subProgress(progress, 0.0, 0.45);
  if (o.precomputed_scene_graph) {
    r.scene_graph = *o.precomputed_scene_graph;
    std::vector<int> ids;
    for (const auto& s : sessions) ids.push_back(s.info.id);
    graph::reresolveSceneGraph(r.scene_graph, ids, o.loop_overrides, o.scene_graph.graph);
  } else {
    auto sg = graph::buildSceneGraph(sessions, o.scene_graph, o.loop_overrides, sg_progress);
    if (!sg) return tl::unexpected(sg.error());
    r.scene_graph = std::move(*sg);
  }
  r.timings_s["scene_graph"] = since(t0);
  for (const auto& w : r.scene_graph.warnings) r.warnings.push_back(w);
  std::vector<Trajectory> root_poses;
  for (size_t s = 0; s < sessions.size(); ++s)
    root_poses.push_back(r.scene_graph.rootPoses(sessions[s], int(s)));
  for (const auto& g : r.scene_graph.graph.scenes) {
    SceneOutcome scene;
    scene.id = g.id, scene.root = g.root, scene.sessions = g.sessions;
    r.scenes.push_back(scene);
  }
  r.initial_poses = root_poses;
  r.reached = Stage::SceneGraph;
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "cancelled after the scene graph");

  // 2. RTK alignment, per session in its scene's root frame, then one georeference per scene.
  t0 = Clock::now();
  if (o.use_rtk && r.has_origin) {
    rtk::TimeAlignmentConfig rc = o.rtk;
    rc.estimate_offset = o.time_alignment;
    rc.nominal_offset_s = o.nominal_clock_offset_s;
    for (size_t s = 0; s < sessions.size(); ++s) {
      progress.report(0.45 + 0.1 * double(s) / double(sessions.size()),
                      sessions[s].info.name + ": RTK alignment");
      if (!sessions[s].hasRtk()) {
        r.warnings.push_back(sessions[s].info.name + ": no RTK fix: runs LiDAR-only");
        continue;
      }
      r.rtk[s] =
          rtk::alignSessionRtk({sessions[s].info.name, root_poses[s], sessions[s].rtk}, frame, rc);
      if (!r.rtk[s].ok) r.warnings.push_back(r.rtk[s].message);
    }
  }
  for (auto& scene : r.scenes) {
    scene.georeferenced = sceneGeoreference(scene.sessions, root_poses, r.rtk, scene.T_enu_root,
                                            scene.rtk_fit_rmse_m);
    if (!scene.georeferenced && o.use_rtk)
      r.warnings.push_back("scene " + std::to_string(scene.id) +
                           ": no usable RTK: written in its root session's odometry frame");
    for (int s : scene.sessions)
      for (auto& p : r.initial_poses[size_t(s)]) p.T_world_body = scene.T_enu_root * p.T_world_body;
    // RTK means are in ENU already; the root-frame copies follow the scene transform.
  }
  r.poses = r.coarse_poses = r.initial_poses;
  r.timings_s["rtk"] = since(t0);
  r.reached = Stage::Rtk;
  if (o.until == Stage::SceneGraph || o.until == Stage::Rtk) return r;

  // 3. Coarse, 4. fine, per scene.
  double coarse_s = 0.0, fine_s = 0.0;
  for (size_t k = 0; k < r.scenes.size(); ++k) {
    auto& scene = r.scenes[k];
    const auto problem = sceneProblem(sessions, r, scene, o.use_rtk, scene.keyframes);
    t0 = Clock::now();
    optim::CoarseConfig cc = o.coarse;
    cc.use_rtk = o.use_rtk && scene.georeferenced;
    auto coarse_progress = subProgress(progress, 0.55 + 0.15 * double(k) / double(r.scenes.size()),
                                       0.55 + 0.15 * double(k + 1) / double(r.scenes.size()));
    scene.coarse = optim::optimizeCoarse(problem, cc, coarse_progress);
    if (scene.coarse.cancelled) return fail(ErrorCode::Cancelled, "coarse stage cancelled");
    if (!scene.coarse.ok)
      r.warnings.push_back("scene " + std::to_string(scene.id) +
                           ": coarse: " + scene.coarse.message);
    applyScenePoses(problem, scene.coarse.keyframe_poses, r.coarse_poses);
    coarse_s += since(t0);
    if (o.until == Stage::Coarse) continue;
    t0 = Clock::now();
    optim::FineConfig fc = o.fine;
    fc.graph = cc;
    auto fine_progress = subProgress(progress, 0.7 + 0.25 * double(k) / double(r.scenes.size()),
                                     0.7 + 0.25 * double(k + 1) / double(r.scenes.size()));
    scene.fine = optim::optimizeFine(problem, scene.coarse.keyframe_poses, fc, fine_progress);
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "fine stage cancelled");
    // The last accepted step's poses (a dropped step carries the previous ones).
    const auto& last =
        scene.fine.empty() ? scene.coarse.keyframe_poses : scene.fine.back().keyframe_poses;
    applyScenePoses(problem, last, r.poses);
    fine_s += since(t0);
  }
  if (o.until == Stage::Coarse) r.poses = r.coarse_poses;
  r.timings_s["coarse"] = coarse_s;
  r.timings_s["fine"] = fine_s;
  r.reached = o.until == Stage::Coarse ? Stage::Coarse : Stage::Fine;
  return r;
}

Expected<void> writeRunOutputs(const std::vector<io::Session>& sessions, RunResult& r,
                               const RunOptions&, const OutputOptions& output,
                               const std::string& out_dir, ProgressSink& progress) {
  const auto t0 = Clock::now();
  std::error_code ec;
  std::filesystem::create_directories(out_dir + "/poses", ec);
  if (ec)
    return fail(ErrorCode::WriteFailed, "cannot create the output folder: " + ec.message(),
                out_dir);
  const io::EnuFrame frame(r.origin);
  for (size_t s = 0; s < sessions.size(); ++s)
    if (auto ok = io::writeTum(out_dir + "/poses/" + sessions[s].info.name + ".txt", r.poses[s]);
        !ok)
      return tl::unexpected(ok.error());
  std::string crs = "local ENU";
  if (output.write_map) {
    // One map per scene graph when there are several.
    std::vector<std::vector<int>> groups;
    if (r.scenes.empty()) {
      groups.emplace_back();
      for (size_t s = 0; s < sessions.size(); ++s) groups.back().push_back(int(s));
    } else {
      for (const auto& scene : r.scenes) groups.push_back(scene.sessions);
    }
    for (size_t g = 0; g < groups.size(); ++g) {
      std::vector<exporter::SessionMapInput> inputs;
      for (int s : groups[g]) {
        exporter::SessionMapInput in;
        in.session = &sessions[size_t(s)];
        in.poses_enu = r.poses[size_t(s)];
        in.time_offset_s = r.rtk[size_t(s)].ok ? r.rtk[size_t(s)].offset_s : 0.0;
        inputs.push_back(std::move(in));
      }
      exporter::MapExportOptions mo = output.map;
      const bool geo = !r.scenes.empty() ? r.scenes[g].georeferenced && r.has_origin : r.has_origin;
      if (!geo) mo.crs = exporter::CrsChoice::LocalEnu;
      const std::string stem =
          out_dir + (groups.size() > 1 ? "/map_scene" + std::to_string(g) : "/map");
      auto sub = subProgress(progress, double(g) / double(groups.size()),
                             double(g + 1) / double(groups.size()));
      auto result = exporter::exportMap(inputs, frame, mo, stem, sub);
      if (!result) return tl::unexpected(result.error());
      if (g == 0) crs = result->crs_name;
    }
  }
  r.timings_s["export"] = since(t0);
  std::ifstream status("/proc/self/status");
  double peak = 0.0;
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) peak = std::stod(line.substr(6)) / 1024.0;
  std::ofstream report(out_dir + "/report.json");
  report << reportJson(sessions, r, crs, peak);
  if (!report)
    return fail(ErrorCode::WriteFailed, "cannot write report.json", out_dir + "/report.json");
  return {};
}

namespace {

nlohmann::json matrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a.push_back(m(i, j));
  return a;
}

nlohmann::json stepJson(const optim::StepResult& s) {
  nlohmann::json f = nlohmann::json::array();
  for (const auto& t : s.factors)
    f.push_back({{"type", t.type},
                 {"count", t.count},
                 {"cost_before", t.cost_before},
                 {"cost_after", t.cost_after},
                 {"rms_before", t.rms_before},
                 {"rms_after", t.rms_after}});
  return {{"ok", s.ok},
          {"message", s.message},
          {"cost_before", s.cost_before},
          {"cost_after", s.cost_after},
          {"iterations", s.iterations},
          {"seconds", s.seconds},
          {"planes", s.planes},
          {"plane_points", s.plane_points},
          {"mean_thickness_m", s.mean_thickness_m},
          {"factors", f}};
}

}  // namespace

std::string reportJson(const std::vector<io::Session>& sessions, const RunResult& r,
                       const std::string& crs, double peak_rss_mb) {
  nlohmann::json j;
  j["enu_origin"] = {r.origin.lat_deg, r.origin.lon_deg, r.origin.alt_m};
  j["georeferenced"] = r.has_origin;
  j["crs"] = crs;
  j["stage_reached"] = stageName(r.reached);
  const auto& sg = r.scene_graph;
  j["sessions"] = nlohmann::json::array();
  for (size_t s = 0; s < sessions.size(); ++s) {
    const auto& a = r.rtk[s];
    nlohmann::json e{
        {"name", sessions[s].info.name},
        {"id", sessions[s].info.id},
        {"scene", s < sg.graph.scene_of_session.size() ? sg.graph.scene_of_session[s] : 0},
        {"scans", sessions[s].poses.size()},
        {"keyframes", s < sg.keyframes.by_session.size() ? sg.keyframes.by_session[s].size() : 0},
        {"rtk_samples_used", a.ok ? a.samples_used : 0},
        {"rtk_to_scene_rmse_m", a.ok ? a.residual_rmse_m : 0.0}};
    if (a.ok) {
      e["time_offset_s"] = a.offset_s;
      e["time_offset_dtw_s"] = a.offset_dtw_s;
      e["time_offset_refined_s"] = a.offset_refined_s;
      e["gp"] = {{"length_s", a.gp.hyper.length_s},
                 {"sigma_f_m", a.gp.hyper.sigma_f_m},
                 {"lambda", a.gp.hyper.lambda},
                 {"log_likelihood", a.gp.log_likelihood}};
    } else {
      e["time_offset_s"] = nullptr;
    }
    j["sessions"].push_back(e);
  }
  j["scenes"] = nlohmann::json::array();
  for (const auto& scene : r.scenes) {
    nlohmann::json ids = nlohmann::json::array();
    for (int s : scene.sessions) ids.push_back(sessions[size_t(s)].info.id);
    nlohmann::json fine = nlohmann::json::array();
    for (const auto& step : scene.fine) fine.push_back(stepJson(step));
    j["scenes"].push_back({{"id", scene.id},
                           {"root", sessions[size_t(scene.root)].info.id},
                           {"sessions", ids},
                           {"frame", scene.georeferenced ? "enu" : "odometry"},
                           {"rtk_fit_rmse_m", scene.rtk_fit_rmse_m},
                           {"coarse", stepJson(scene.coarse)},
                           {"fine", fine}});
  }
  j["loops"] = nlohmann::json::array();
  for (const auto& l : sg.loops) {
    j["loops"].push_back({{"session_a", sessions[size_t(l.session_a)].info.id},
                          {"time_a", l.time_a},
                          {"session_b", sessions[size_t(l.session_b)].info.id},
                          {"time_b", l.time_b},
                          {"kind", l.kind == graph::LoopKind::Inter ? "inter" : "intra"},
                          {"accepted", l.accepted},
                          {"reason", l.reason},
                          {"manual", l.manual},
                          {"votes", l.votes},
                          {"consistent_pairs", l.consistent_pairs},
                          {"plane_overlap", l.plane_overlap},
                          {"icp_fitness", l.icp_fitness},
                          {"icp_rmse_m", l.icp_rmse_m},
                          {"T_a_b", matrixJson(l.T_a_b.matrix())}});
  }
  j["loop_statistics"] = {{"keyframes", sg.keyframes.keyframes.size()},
                          {"candidates", sg.stats.candidates},
                          {"descriptor_verified", sg.stats.descriptor_verified},
                          {"icp_verified", sg.stats.icp_verified},
                          {"descriptor_ms_per_keyframe", sg.keyframes.descriptor_ms_per_keyframe},
                          {"retrieval_ms_per_query", sg.stats.retrieval_ms_per_query},
                          {"icp_ms_per_loop", sg.stats.icp_ms_per_loop}};
  j["timings_s"] = nlohmann::json::object();
  for (const auto& [k, v] : r.timings_s) j["timings_s"][k] = v;
  j["peak_rss_mb"] = peak_rss_mb;
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

}  // namespace umf::pipeline
