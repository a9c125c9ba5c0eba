#include "pipeline/run.h"

#include "pipeline/figures_json.h"

#include "pipeline/step_json.h"

#include "pipeline/overlap_check.h"
#include "pipeline/rtk_json.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/memory.h"
#include "common/versions.h"
#include "eval/checkpoint_json.h"
#include "export/trajectory_export.h"
#include "io/tum.h"
#include "pipeline/parameters.h"
#include "rtk/rigid_align.h"

namespace umf::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A sub-range [from, to) of the overall progress, cancelled with it.
ProgressSink subProgress(ProgressSink& parent, double from, double to) {
  return parent.child(from, to);
}

// One rigid ENU <- root transform for a scene from every RTK-aligned session's scans.
bool sceneGeoreference(const std::vector<int>& members, const std::vector<Trajectory>& root_poses,
                       const std::vector<rtk::SessionRtkResult>& rtk, Eigen::Isometry3d& T_enu_root,
                       double& rmse, bool with_rejected = false) {
  std::vector<Eigen::Vector3d> src, dst;
  for (int s : members) {
    if (with_rejected ? !rtk[size_t(s)].ok : !rtk[size_t(s)].usable()) continue;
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
                            const SceneOutcome& scene, bool use_rtk, const std::vector<int>& fixed,
                            std::vector<size_t>& keyframes_out) {
  optim::Problem problem;
  const auto& set = r.scene_graph.keyframes;
  std::map<size_t, size_t> local;  // global keyframe -> problem keyframe
  for (int s : scene.sessions) {
    optim::Track track;
    track.session = s;
    track.fixed = std::find(fixed.begin(), fixed.end(), s) != fixed.end();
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
    // Inside a dropout the GP only interpolates between the fixes on either side, and its
    // predictions there are one correlated guess, not measurements; the odometry bridges it.
    const bool dropped = std::find(r.rtk_dropped_by_coarse.begin(), r.rtk_dropped_by_coarse.end(),
                                   s) != r.rtk_dropped_by_coarse.end();
    const auto bias = r.rtk_bias_by_coarse.find(s);
    const Eigen::Vector3d shift =
        bias != r.rtk_bias_by_coarse.end() ? bias->second : Eigen::Vector3d::Zero();
    if (use_rtk && scene.georeferenced && a.usable() && !dropped)
      for (size_t i = 0; i < a.predictions.size(); ++i)
        if (a.predictions[i].valid && !a.predictions[i].in_gap)
          track.rtk.push_back({i, a.predictions[i].mean - shift,
                               a.predictions[i].variance.asDiagonal(),
                               a.predictions[i].fix != io::FixType::RtkFixed});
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

// Where the RTK-to-scene SVD of a session's own-frame RTK alignment looked (its start-up
// window), how its root-frame poses sit on its odometry: the rigid BFS transform when the root
// frame is rigid, the best rigid fit of the odometry onto the loop-refined poses otherwise.
Eigen::Isometry3d startWindowFrameChange(const Trajectory& odometry, const Trajectory& root,
                                         const rtk::SessionRtkResult& own,
                                         const rtk::TimeAlignmentConfig& config,
                                         const Eigen::Isometry3d& rigid) {
  const auto& window = own.odometry_window;
  const double t0 = window.t_start_s - config.hover_lead_s,
               t1 = window.t_s.empty() ? t0 : window.t_s.back();
  std::vector<Eigen::Vector3d> src, dst, all_src, all_dst;
  for (size_t i = 0; i < odometry.size() && i < root.size(); ++i) {
    all_src.push_back(odometry[i].T_world_body.translation());
    all_dst.push_back(root[i].T_world_body.translation());
    if (odometry[i].t_s >= t0 && odometry[i].t_s <= t1)
      src.push_back(all_src.back()), dst.push_back(all_dst.back());
  }
  auto fit = rtk::rigidAlign(src, dst, rtk::AlignMode::Auto);
  if (!fit.ok) fit = rtk::rigidAlign(all_src, all_dst, rtk::AlignMode::Auto);
  return fit.ok ? fit.T_dst_src : rigid;
}

// The RTK alignment at a given (wrong) clock offset, judged by the self-check as if the
// estimator had returned it.
rtk::SessionRtkResult withClockError(const rtk::SessionRtkInput& input, const io::EnuFrame& frame,
                                     rtk::TimeAlignmentConfig config, double offset_s) {
  config.estimate_offset = false, config.nominal_offset_s = offset_s;
  auto result = rtk::alignSessionRtk(input, frame, config);
  result.rejected = result.ok && result.check.suspect;
  if (result.rejected)
    result.message = input.name + ": RTK rejected: " + result.check.reason +
                     "; its RTK is left out of the georeference and the coarse graph";
  return result;
}

void applyScenePoses(const optim::Problem& problem, const std::vector<Eigen::Isometry3d>& kf_poses,
                     std::vector<Trajectory>& poses) {
  for (const auto& track : problem.tracks)
    poses[size_t(track.session)] = optim::correctedScanPoses(track, kf_poses);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

std::vector<SessionConsistency> sessionConsistency(const optim::Problem& p,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const Eigen::Vector3d& lever_arm) {
  std::vector<SessionConsistency> out(p.tracks.size());
  std::vector<size_t> track_of(poses.size(), 0);
  for (size_t t = 0; t < p.tracks.size(); ++t) {
    out[t].session = p.tracks[t].session;
    for (size_t k : p.tracks[t].keyframes) track_of[k] = t;
  }
  std::vector<std::vector<double>> loop_errors(p.tracks.size());
  for (const auto& loop : p.loops) {
    const size_t ta = track_of[loop.a], tb = track_of[loop.b];
    if (ta == tb) continue;
    const Eigen::Isometry3d T_a_b = poses[loop.a].inverse() * poses[loop.b];
    const double e = (T_a_b.translation() - loop.T_a_b.translation()).norm();
    loop_errors[ta].push_back(e), loop_errors[tb].push_back(e);
  }
  for (size_t t = 0; t < p.tracks.size(); ++t) {
    out[t].inter_loops = loop_errors[t].size();
    out[t].loop_error_m = median(loop_errors[t]);
    const auto& track = p.tracks[t];
    if (track.rtk.empty()) continue;
    const Trajectory scans = optim::correctedScanPoses(track, poses);
    double sum = 0.0;
    for (const auto& obs : track.rtk) {
      const Eigen::Vector3d r = scans[obs.scan].T_world_body * lever_arm - obs.mean;
      sum += r.dot(obs.covariance.ldlt().solve(r)) / 3.0;
    }
    out[t].rtk_factors = track.rtk.size();
    out[t].rtk_whitened_rms = std::sqrt(sum / double(track.rtk.size()));
  }
  return out;
}

// Below this a session's inter-session loops are within what ICP loops scatter by on their own
// (0.17–0.22 m at the median on `small` after a clean coarse solve).
constexpr double kMinLoopDisagreementM = 0.5;

// The constant offset of session s's RTK: at each of its keyframes that an inter-session loop
// ties to another session, its RTK mean minus where that loop puts it from the other session
// (solved without s's RTK, so placed by its own RTK); the per-axis median over those loops.
Eigen::Vector3d rtkBias(const optim::Problem& p, const optim::StepResult& step, int s,
                        const std::vector<rtk::GpPrediction>& rtk) {
  std::vector<int> session_of(step.keyframe_poses.size(), -1);
  std::vector<size_t> scan_of(step.keyframe_poses.size(), 0);
  for (const auto& t : p.tracks)
    for (size_t j = 0; j < t.keyframes.size(); ++j)
      session_of[t.keyframes[j]] = t.session, scan_of[t.keyframes[j]] = t.keyframe_scans[j];
  std::array<std::vector<double>, 3> d;
  for (const auto& loop : p.loops) {
    const auto& poses = step.keyframe_poses;
    // mine: the keyframe of s; implied: its pose from the other end of the loop.
    size_t mine = 0;
    Eigen::Isometry3d implied;
    if (session_of[loop.a] == s && session_of[loop.b] != s)
      mine = loop.a, implied = poses[loop.b] * loop.T_a_b.inverse();
    else if (session_of[loop.b] == s && session_of[loop.a] != s)
      mine = loop.b, implied = poses[loop.a] * loop.T_a_b;
    else
      continue;
    const auto& prediction = rtk[scan_of[mine]];
    if (!prediction.valid || prediction.in_gap) continue;
    const Eigen::Vector3d r = prediction.mean - implied.translation();
    for (int k = 0; k < 3; ++k) d[size_t(k)].push_back(r[k]);
  }
  return {median(d[0]), median(d[1]), median(d[2])};
}

// The largest median inter-session loop error of a solved scene's sessions (those with at
// least three such loops).
double worstLoopError(const std::vector<SessionConsistency>& stats) {
  double worst = 0.0;
  for (const auto& c : stats)
    if (c.inter_loops >= 3) worst = std::max(worst, c.loop_error_m);
  return worst;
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

Stage stageOfTiming(const StageTiming& timing) {
  const std::string stage = timing.name.substr(0, timing.name.find('/'));
  return parseStage(stage).value_or(Stage::Export);
}

namespace {

// Adds `entries`, each replacing an earlier entry of the same name (a re-run step).
void recordTimings(RunResult& r, const StageTimings& entries) {
  for (const auto& t : entries) {
    std::erase_if(r.stage_timings, [&](const StageTiming& old) { return old.name == t.name; });
    r.stage_timings.push_back(t);
  }
}

void eraseTimingsAfter(RunResult& r, Stage stage) {
  std::erase_if(r.stage_timings, [&](const StageTiming& t) {
    return static_cast<int>(stageOfTiming(t)) > static_cast<int>(stage);
  });
}

}  // namespace

// Per scene: the optimisation problem (pointing into the sessions and the scene graph's
// keyframes) and the fine stepper working on it.
struct StagedRun::FineState {
  std::vector<optim::Problem> problems;
  std::vector<std::unique_ptr<optim::FineStepper>> steppers;
};

StagedRun::StagedRun(const std::vector<io::Session>& sessions, RunOptions options)
    : sessions_(&sessions), options_(std::move(options)) {
  resetTo(Stage::Import);
}

StagedRun::~StagedRun() = default;

void StagedRun::setOptions(const RunOptions& options, Stage changed) {
  options_ = options;
  if (changed == Stage::Import || changed == Stage::SceneGraph) {
    resetTo(Stage::Import);
  } else {
    const Stage before = static_cast<Stage>(static_cast<int>(changed) - 1);
    if (static_cast<int>(result_.reached) > static_cast<int>(before)) resetTo(before);
  }
}

void StagedRun::resetTo(Stage stage) {
  const auto& sessions = *sessions_;
  if (stage == Stage::Import) {
    RunResult r;
    const auto origin =
        options_.enu_origin ? options_.enu_origin : io::defaultProjectOrigin(sessions);
    r.has_origin = origin.has_value();
    r.origin = origin.value_or(io::Geodetic{0, 0, 0});
    if (!r.has_origin)
      r.warnings.push_back("no RTK fix and no enu_origin in any session: nothing is georeferenced");
    for (const auto& s : sessions) {
      r.initial_poses.push_back(s.poses);
      for (const auto& w : s.warnings) r.warnings.push_back(w);
    }
    r.poses = r.coarse_poses = r.initial_poses;
    r.rtk.assign(sessions.size(), {});
    result_ = std::move(r);
    fine_.reset();
    return;
  }
  if (static_cast<int>(result_.reached) <= static_cast<int>(stage)) return;
  auto& r = result_;
  eraseTimingsAfter(r, stage);
  std::erase_if(r.flags,
                [&](const Flag& f) { return static_cast<int>(f.stage) > static_cast<int>(stage); });
  if (static_cast<int>(stage) <= static_cast<int>(Stage::Rtk))
    r.rtk_dropped_by_coarse.clear(), r.rtk_bias_by_coarse.clear();
  if (stage == Stage::SceneGraph) {
    // The scene graph's root-frame poses, no RTK, no georeference.
    r.rtk.assign(sessions.size(), {});
    for (size_t s = 0; s < sessions.size(); ++s)
      r.initial_poses[s] = r.scene_graph.rootPoses(sessions[s], int(s));
    for (auto& scene : r.scenes) {
      SceneOutcome fresh;
      fresh.id = scene.id, fresh.root = scene.root, fresh.sessions = scene.sessions;
      scene = std::move(fresh);
    }
  }
  if (static_cast<int>(stage) <= static_cast<int>(Stage::Rtk)) {
    for (auto& scene : r.scenes)
      scene.coarse = {}, scene.consistency.clear(), scene.keyframes.clear();
    r.coarse_poses = r.initial_poses;
  }
  for (auto& scene : r.scenes) scene.fine.clear();
  r.poses =
      static_cast<int>(stage) >= static_cast<int>(Stage::Coarse) ? r.coarse_poses : r.initial_poses;
  if (static_cast<int>(stage) < static_cast<int>(Stage::Coarse)) fine_.reset();
  if (fine_) {  // back to the coarse result: fresh steppers
    for (size_t k = 0; k < r.scenes.size(); ++k)
      fine_->steppers[k] = std::make_unique<optim::FineStepper>(
          fine_->problems[k], r.scenes[k].coarse.keyframe_poses, fineConfig(k));
  }
  r.reached = stage;
}

bool StagedRun::fineDone() const {
  if (!fine_) return false;
  for (const auto& s : fine_->steppers)
    if (!s->done()) return false;
  return true;
}

double StagedRun::mapThickness(double planarity_m) const {
  const auto& r = result_;
  if (static_cast<int>(r.reached) < static_cast<int>(Stage::SceneGraph)) return 0.0;
  double sum = 0.0, weight = 0.0;
  for (const auto& scene : r.scenes) {
    std::vector<size_t> keyframes;
    const auto problem = sceneProblem(*sessions_, r, scene, false, {}, keyframes);
    std::vector<Eigen::Isometry3d> poses;
    for (size_t g : keyframes) {
      const auto& kf = r.scene_graph.keyframes.keyframes[g];
      poses.push_back(r.poses[size_t(kf.session)][kf.scan].T_world_body);
    }
    if (poses.empty()) continue;
    const double t = optim::planeMapThickness(problem, poses, planarity_m, options_.fine);
    sum += t * double(poses.size()), weight += double(poses.size());
  }
  return weight > 0 ? sum / weight : 0.0;
}

Expected<void> StagedRun::runSceneGraph(ProgressSink& progress) {
  resetTo(Stage::Import);
  const auto& sessions = *sessions_;
  auto& r = result_;
  if (sessions.empty()) return fail(ErrorCode::InvalidArgument, "no sessions to process");
  const auto t0 = Clock::now();
  const StageClock clock;
  if (options_.precomputed_scene_graph) {
    r.scene_graph = *options_.precomputed_scene_graph;
    reresolve();
  } else {
    graph::SceneGraphConfig config = options_.scene_graph;
    config.graph.rtk_gate = config.graph.rtk_gate && options_.use_rtk;  // LiDAR-only: no RTK
    config.proposals.enabled = config.proposals.enabled && options_.use_rtk;
    // The prior aligns each session's RTK as the RTK stage will (which then reuses it).
    config.rtk_alignment = options_.rtk;
    config.rtk_alignment.estimate_offset = true, config.rtk_alignment.nominal_offset_s = 0.0;
    auto sg = graph::buildSceneGraph(sessions, config, options_.loop_overrides, progress);
    if (!sg) return tl::unexpected(sg.error());
    r.scene_graph = std::move(*sg);
  }
  if (!options_.manual_loops.empty()) {
    addManualLoops();
    reresolve();
  }
  r.timings_s["scene_graph"] = since(t0);
  eraseTimingsAfter(r, Stage::Import);
  recordTimings(r, {clock.stop("scene_graph", double(r.scene_graph.keyframes.keyframes.size()),
                               "keyframes")});
  recordTimings(r, r.scene_graph.timings);
  adoptSceneGraph();
  return {};
}

void StagedRun::adoptSceneGraph() {
  const auto& sessions = *sessions_;
  auto& r = result_;
  for (const auto& w : r.scene_graph.warnings) r.warnings.push_back(w);
  r.scenes.clear();
  for (const auto& g : r.scene_graph.graph.scenes) {
    SceneOutcome scene;
    scene.id = g.id, scene.root = g.root, scene.sessions = g.sessions;
    r.scenes.push_back(scene);
  }
  for (size_t s = 0; s < sessions.size(); ++s)
    r.initial_poses[s] = r.scene_graph.rootPoses(sessions[s], int(s));
  r.poses = r.coarse_poses = r.initial_poses;
  r.rtk.assign(sessions.size(), {});
  fine_.reset();
  r.reached = Stage::SceneGraph;
}

// RANSAC per session pair and BFS again over the current loops and the user's verdicts.
void StagedRun::reresolve() {
  std::vector<int> ids;
  for (const auto& s : *sessions_) ids.push_back(s.info.id);
  graph::reresolveSceneGraph(result_.scene_graph, ids, options_.loop_overrides,
                             options_.scene_graph.graph);
}

// Replaces the manual loops in the scene graph by those of the options, each verified by ICP
// from its guess; the user's loop is forced (RANSAC does not overrule it) when ICP accepts it.
void StagedRun::addManualLoops() {
  auto& sg = result_.scene_graph;
  std::erase_if(sg.loops, [](const graph::Loop& l) { return l.manual; });
  auto nearest = [&](int session, double t) {
    size_t best = SIZE_MAX;
    double best_dt = 1e300;
    for (size_t g : sg.keyframes.by_session[size_t(session)])
      if (const double dt = std::abs(sg.keyframes.keyframes[g].t_s - t); dt < best_dt)
        best = g, best_dt = dt;
    return best;
  };
  for (const auto& m : options_.manual_loops) {
    if (m.session_a < 0 || m.session_b < 0 ||
        size_t(std::max(m.session_a, m.session_b)) >= sg.keyframes.by_session.size())
      continue;
    const size_t a = nearest(m.session_a, m.time_a), b = nearest(m.session_b, m.time_b);
    if (a == SIZE_MAX || b == SIZE_MAX || a == b) continue;
    graph::Loop loop =
        graph::verifyLoop(sg.keyframes, a, b, m.guess_T_a_b, options_.scene_graph.loops);
    loop.manual = true;
    loop.forced = loop.verified;
    if (!loop.verified) result_.warnings.push_back("manual loop rejected by ICP: " + loop.reason);
    sg.loops.push_back(std::move(loop));
  }
}

Expected<void> StagedRun::setLoopDecisions(const std::vector<graph::LoopOverride>& overrides,
                                           const std::vector<ManualLoop>& manual) {
  options_.loop_overrides = overrides;
  options_.manual_loops = manual;
  if (static_cast<int>(result_.reached) < static_cast<int>(Stage::SceneGraph)) return {};
  addManualLoops();
  reresolve();
  adoptSceneGraph();
  return {};
}

Expected<void> StagedRun::reverifyLoops(const std::vector<size_t>& indices,
                                        ProgressSink& progress) {
  if (static_cast<int>(result_.reached) < static_cast<int>(Stage::SceneGraph))
    return fail(ErrorCode::InvalidArgument, "no scene graph yet: run it first");
  auto& sg = result_.scene_graph;
  for (size_t k = 0; k < indices.size(); ++k) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "re-verification cancelled");
    const size_t i = indices[k];
    if (i >= sg.loops.size())
      return fail(ErrorCode::InvalidArgument, "no loop " + std::to_string(i));
    progress.report(double(k) / double(indices.size()), "ICP re-verification");
    const graph::Loop old = sg.loops[i];
    graph::Loop fresh = graph::verifyLoop(sg.keyframes, old.kf_a, old.kf_b, old.T_a_b_guess,
                                          options_.scene_graph.loops);
    fresh.votes = old.votes, fresh.consistent_pairs = old.consistent_pairs;
    fresh.plane_overlap = old.plane_overlap, fresh.manual = old.manual;
    sg.loops[i] = std::move(fresh);
  }
  reresolve();
  adoptSceneGraph();
  return {};
}

// The scene graph's RTK prior aligned session s in its odometry frame with the same options and
// origin: the RTK stage then only moves that result into the root frame.
bool StagedRun::reusableOwnRtk(size_t s, const rtk::TimeAlignmentConfig& config) const {
  const auto& sg = result_.scene_graph;
  const auto& o = sg.own_rtk_origin;
  return config.estimate_offset && s < sg.own_rtk.size() && sg.own_rtk[s].ok &&
         s < sg.graph.T_root_odom.size() && sg.own_rtk_config == config &&
         o.lat_deg == result_.origin.lat_deg && o.lon_deg == result_.origin.lon_deg &&
         o.alt_m == result_.origin.alt_m;
}

Expected<void> StagedRun::runRtk(ProgressSink& progress) {
  if (static_cast<int>(result_.reached) < static_cast<int>(Stage::SceneGraph))
    if (auto ok = runSceneGraph(progress); !ok) return ok;
  resetTo(Stage::SceneGraph);
  const auto& sessions = *sessions_;
  auto& r = result_;
  const auto t0 = Clock::now();
  const StageClock clock;
  const io::EnuFrame frame(r.origin);
  std::vector<Trajectory> root_poses = r.initial_poses;
  if (options_.use_rtk && r.has_origin) {
    rtk::TimeAlignmentConfig rc = options_.rtk;
    rc.estimate_offset = options_.time_alignment;
    rc.nominal_offset_s = options_.nominal_clock_offset_s;
    for (size_t s = 0; s < sessions.size(); ++s) {
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "RTK alignment cancelled");
      progress.report(double(s) / double(sessions.size()),
                      sessions[s].info.name + ": RTK alignment");
      if (!sessions[s].hasRtk()) {
        r.warnings.push_back(sessions[s].info.name + ": no RTK fix: runs LiDAR-only");
        continue;
      }
      r.rtk[s] = reusableOwnRtk(s, rc)
                     ? rtk::reframeRtk(r.scene_graph.own_rtk[s],
                                       startWindowFrameChange(sessions[s].poses, root_poses[s],
                                                              r.scene_graph.own_rtk[s], rc,
                                                              r.scene_graph.graph.T_root_odom[s]))
                     : rtk::alignSessionRtk({sessions[s].info.name, root_poses[s], sessions[s].rtk},
                                            frame, rc, progress);
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "RTK alignment cancelled");
      if (const auto fault = options_.injected_clock_error_s.find(int(s));
          fault != options_.injected_clock_error_s.end() && r.rtk[s].ok)
        r.rtk[s] = withClockError({sessions[s].info.name, root_poses[s], sessions[s].rtk}, frame,
                                  rc, r.rtk[s].offset_s + fault->second);
      if (!r.rtk[s].ok) r.warnings.push_back(r.rtk[s].message);
      raiseRtkFlags(int(s));
    }
  }
  for (auto& scene : r.scenes) {
    scene.georeferenced = sceneGeoreference(scene.sessions, root_poses, r.rtk, scene.T_enu_root,
                                            scene.rtk_fit_rmse_m);
    // A scene whose only RTK was rejected is still placed by it, rigidly (metres, not the
    // odometry frame's hundreds); the coarse graph then holds no RTK factor of it.
    if (!scene.georeferenced && options_.use_rtk &&
        sceneGeoreference(scene.sessions, root_poses, r.rtk, scene.T_enu_root, scene.rtk_fit_rmse_m,
                          true)) {
      scene.georeferenced = true;
      r.warnings.push_back("scene " + std::to_string(scene.id) +
                           ": placed rigidly by RTK its self-check rejected (RMSE " +
                           std::to_string(scene.rtk_fit_rmse_m) + " m): check it");
    }
    if (!scene.georeferenced && options_.use_rtk)
      r.warnings.push_back("scene " + std::to_string(scene.id) +
                           ": no usable RTK: written in its root session's odometry frame");
    for (int s : scene.sessions)
      for (auto& p : r.initial_poses[size_t(s)]) p.T_world_body = scene.T_enu_root * p.T_world_body;
  }
  r.poses = r.coarse_poses = r.initial_poses;
  r.timings_s["rtk"] = since(t0);
  recordTimings(r, {clock.stop("rtk", double(sessions.size()), "sessions")});
  r.reached = Stage::Rtk;
  return {};
}

std::vector<const Flag*> RunResult::flagsOf(int s) const {
  std::vector<const Flag*> out;
  for (const auto& f : flags)
    if (f.session == s || f.other_session == s) out.push_back(&f);
  return out;
}

void StagedRun::raiseFlag(Flag flag) {
  result_.warnings.push_back(flag.message);
  result_.flags.push_back(std::move(flag));
}

void StagedRun::raiseRtkFlags(int s) {
  auto& a = result_.rtk[size_t(s)];
  const auto& name = (*sessions_)[size_t(s)].info.name;
  const auto& forced = options_.forced_rtk_sessions;
  a.forced = a.rejected && std::find(forced.begin(), forced.end(), s) != forced.end();
  if (!a.ok) return;
  const double max_sigma_s = options_.rtk.clock.max_offset_sigma_s;
  const double max_along_m = options_.rtk.clock.max_along_track_sigma_m;
  const double speed = rtk::speedQuantile((*sessions_)[size_t(s)].poses, 0.9);
  const double along_m = a.offset_sigma_s * speed;
  if (!a.rejected && (a.offset_sigma_s > max_sigma_s || along_m > max_along_m)) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "%s: clock offset uncertain: σ %.0f ms (limit %.0f ms) from %zu RTK-fixed "
                  "segments, %.2f m along the track at %.1f m/s (limit %.2f m); its RTK is "
                  "weighted by that σ along the track",
                  name.c_str(), 1e3 * a.offset_sigma_s, 1e3 * max_sigma_s, a.clock.pooled.segments,
                  along_m, speed, max_along_m);
    raiseFlag({"clock_offset_uncertain", s, -1, 1e3 * a.offset_sigma_s, "ms", text, Stage::Rtk});
  }
  if (!a.check.suspect) return;
  const double figure = a.check.ratio;
  if (!a.rejected)
    raiseFlag({"rtk_suspect", s, -1, figure, "σ", name + ": RTK suspect (" + a.check.reason + ")",
               Stage::Rtk});
  else if (a.forced)
    raiseFlag(
        {"rtk_forced", s, -1, figure, "σ",
         name + ": RTK rejected by its self-check but kept by the user (" + a.check.reason + ")",
         Stage::Rtk});
  else
    raiseFlag({"rtk_rejected", s, -1, figure, "σ", a.message, Stage::Rtk});
}

int StagedRun::coarseRtkOutlier(size_t k, const optim::Problem& problem,
                                const optim::StepResult& step, ProgressSink& progress) {
  auto& r = result_;
  const Eigen::Vector3d& lever = options_.coarse.lever_arm;
  const auto stats = sessionConsistency(problem, step.keyframe_poses, lever);
  const double broken = worstLoopError(stats);
  if (broken <= kMinLoopDisagreementM) return -1;
  // Some session's loops are broken. Which RTK broke them: each session's RTK left out in
  // turn, the culprit is the one whose absence brings the loops back together (a biased
  // session's partners share its broken loops, so the errors alone do not say).
  int best = -1;
  double best_error = broken;
  for (const auto& c : stats) {
    if (c.rtk_factors == 0 || c.inter_loops < 3) continue;
    r.rtk_dropped_by_coarse.push_back(c.session);
    std::vector<size_t> keyframes;
    const auto without = sceneProblem(*sessions_, r, r.scenes[k], options_.use_rtk,
                                      options_.fixed_sessions, keyframes);
    const auto solved = optim::optimizeCoarse(without, coarseConfig(k), progress);
    r.rtk_dropped_by_coarse.pop_back();
    if (!solved.ok) continue;
    const double e = worstLoopError(sessionConsistency(without, solved.keyframe_poses, lever));
    if (e < best_error) best_error = e, best = c.session;
  }
  if (best < 0 || best_error > 0.5 * broken) return -1;  // no single session explains it
  const auto& w = *std::find_if(stats.begin(), stats.end(),
                                [&](const SessionConsistency& c) { return c.session == best; });
  const bool forced = r.rtk[size_t(best)].forced;
  char text[320];
  std::snprintf(text, sizeof text,
                "%s: RTK disagrees with its loops after the coarse solve (inter-session loops "
                "off by %.2f m at the median, %.2f m without its RTK; RTK residuals %.1f σ "
                "RMS): %s",
                (*sessions_)[size_t(best)].info.name.c_str(), w.loop_error_m, best_error,
                w.rtk_whitened_rms,
                forced ? "kept, as the user decided" : "solved again without its RTK");
  raiseFlag({"rtk_loop_disagreement", best, -1, w.loop_error_m, "m", text, Stage::Coarse});
  return forced ? -1 : best;
}

optim::CoarseConfig StagedRun::coarseConfig(size_t scene) const {
  optim::CoarseConfig cc = options_.coarse;
  cc.use_rtk = options_.use_rtk && result_.scenes[scene].georeferenced;
  return cc;
}

optim::FineConfig StagedRun::fineConfig(size_t scene) const {
  optim::FineConfig fc = options_.fine;
  fc.graph = coarseConfig(scene);
  fc.graph.rtk_fixed_correlation_s = fc.rtk_fixed_correlation_s;
  return fc;
}

Expected<void> StagedRun::runCoarse(ProgressSink& progress) {
  if (static_cast<int>(result_.reached) < static_cast<int>(Stage::Rtk))
    if (auto ok = runRtk(progress); !ok) return ok;
  resetTo(Stage::Rtk);
  auto& r = result_;
  auto state = std::make_unique<FineState>();
  state->problems.reserve(r.scenes.size());
  const auto t0 = Clock::now();
  const StageClock clock;
  for (size_t k = 0; k < r.scenes.size(); ++k) {
    auto& scene = r.scenes[k];
    scene.keyframes.clear();
    state->problems.push_back(sceneProblem(*sessions_, r, scene, options_.use_rtk,
                                           options_.fixed_sessions, scene.keyframes));
    auto sub = subProgress(progress, double(k) / double(r.scenes.size()),
                           double(k + 1) / double(r.scenes.size()));
    scene.coarse = optim::optimizeCoarse(state->problems.back(), coarseConfig(k), sub);
    // A session whose RTK pulls against its loops is solved again without its RTK, one at a
    // time, while the loops tie it to sessions whose RTK agrees.
    for (size_t round = 1; round < scene.sessions.size() && scene.coarse.ok; ++round) {
      const int outlier = coarseRtkOutlier(k, state->problems.back(), scene.coarse, sub);
      if (outlier < 0) break;
      auto solve = [&] {
        scene.keyframes.clear();
        state->problems.back() = sceneProblem(*sessions_, r, scene, options_.use_rtk,
                                              options_.fixed_sessions, scene.keyframes);
        scene.coarse = optim::optimizeCoarse(state->problems.back(), coarseConfig(k), sub);
      };
      r.rtk_dropped_by_coarse.push_back(outlier);
      solve();
      if (!scene.coarse.ok) break;
      // A constant offset (a base station's or datum's error) leaves the RTK's shape sound:
      // measured where the loops now hold the session, taken off its RTK, solved again, and
      // kept only when the session then agrees with its loops.
      const Eigen::Vector3d bias = rtkBias(state->problems.back(), scene.coarse, outlier,
                                           r.rtk[size_t(outlier)].predictions);
      r.rtk_dropped_by_coarse.pop_back();
      r.rtk_bias_by_coarse[outlier] = bias;
      solve();
      const auto stats = sessionConsistency(state->problems.back(), scene.coarse.keyframe_poses,
                                            options_.coarse.lever_arm);

      if (scene.coarse.ok && worstLoopError(stats) > kMinLoopDisagreementM) {
        r.rtk_bias_by_coarse.erase(outlier);  // not a constant offset: leave its RTK out
        r.rtk_dropped_by_coarse.push_back(outlier);
        solve();
      } else {
        char text[200];
        std::snprintf(text, sizeof text,
                      "%s: RTK offset by (%.2f, %.2f, %.2f) m from where its loops put it (a base "
                      "station or datum error?): corrected by that constant shift",
                      (*sessions_)[size_t(outlier)].info.name.c_str(), bias.x(), bias.y(),
                      bias.z());
        raiseFlag({"rtk_bias_corrected", outlier, -1, bias.norm(), "m", text, Stage::Coarse});
      }
    }
    if (scene.coarse.ok)
      scene.consistency = sessionConsistency(state->problems.back(), scene.coarse.keyframe_poses,
                                             options_.coarse.lever_arm);
    if (scene.coarse.cancelled) {
      resetTo(Stage::Rtk);
      return fail(ErrorCode::Cancelled, "coarse stage cancelled; the RTK-stage poses are kept");
    }
    if (!scene.coarse.ok)
      r.warnings.push_back("scene " + std::to_string(scene.id) +
                           ": coarse: " + scene.coarse.message);
    applyScenePoses(state->problems.back(), scene.coarse.keyframe_poses, r.coarse_poses);
  }
  for (size_t k = 0; k < r.scenes.size(); ++k)
    state->steppers.push_back(std::make_unique<optim::FineStepper>(
        state->problems[k], r.scenes[k].coarse.keyframe_poses, fineConfig(k)));
  fine_ = std::move(state);
  r.poses = r.coarse_poses;
  r.timings_s["coarse"] = since(t0);
  recordTimings(
      r, {clock.stop("coarse", double(r.scene_graph.keyframes.keyframes.size()), "keyframes")});
  r.timings_s["fine"] = 0.0;
  r.reached = Stage::Coarse;
  return {};
}

Expected<bool> StagedRun::stepFine(ProgressSink& progress) {
  if (!fine_)
    if (auto ok = runCoarse(progress); !ok) return tl::unexpected(ok.error());
  auto& r = result_;
  const auto t0 = Clock::now();
  const StageClock clock;
  size_t iteration = 0;
  for (size_t k = 0; k < r.scenes.size(); ++k) {
    auto& stepper = *fine_->steppers[k];
    if (stepper.done()) continue;
    auto sub = subProgress(progress, double(k) / double(r.scenes.size()),
                           double(k + 1) / double(r.scenes.size()));
    auto step = stepper.step(sub);
    if (step.cancelled) return fail(ErrorCode::Cancelled, "fine step cancelled; poses kept");
    r.scenes[k].fine.push_back(std::move(step));
    iteration = std::max(iteration, r.scenes[k].fine.size());
    applyScenePoses(fine_->problems[k], stepper.poses(), r.poses);
  }
  r.timings_s["fine"] += since(t0);
  recordTimings(r, {clock.stop("fine/iteration " + std::to_string(iteration),
                               double(r.scene_graph.keyframes.keyframes.size()), "keyframes")});
  r.reached = Stage::Fine;
  return !fineDone();
}

Expected<void> StagedRun::runFine(ProgressSink& progress) {
  if (!fine_)
    if (auto ok = runCoarse(progress); !ok) return ok;
  const int budget = std::max(1, options_.fine.max_iterations);
  for (int it = 0; !fineDone(); ++it) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "fine stage cancelled");
    ProgressSink step_progress =
        progress.child(std::min(1.0, double(it) / budget), std::min(1.0, double(it + 1) / budget),
                       "fine iteration " + std::to_string(it + 1) + ": ");
    auto more = stepFine(step_progress);
    if (!more) return tl::unexpected(more.error());
  }
  result_.reached = Stage::Fine;
  return {};
}

Expected<void> StagedRun::runUntil(Stage stage, ProgressSink& progress) {
  const auto at_least = [&](Stage s) {
    return static_cast<int>(result_.reached) >= static_cast<int>(s);
  };
  const double share_sg = at_least(Stage::SceneGraph) ? 0.0 : 0.45;
  auto sg = subProgress(progress, 0.0, share_sg);
  if (stage >= Stage::SceneGraph && !at_least(Stage::SceneGraph))
    if (auto ok = runSceneGraph(sg); !ok) return ok;
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "cancelled after the scene graph");
  auto rtk = subProgress(progress, share_sg, share_sg + 0.1);
  if (stage >= Stage::Rtk && !at_least(Stage::Rtk))
    if (auto ok = runRtk(rtk); !ok) return ok;
  auto coarse = subProgress(progress, share_sg + 0.1, share_sg + 0.2);
  if (stage >= Stage::Coarse && !at_least(Stage::Coarse))
    if (auto ok = runCoarse(coarse); !ok) return ok;
  auto fine = subProgress(progress, share_sg + 0.2, 1.0);
  if (stage >= Stage::Fine && !fineDone())
    if (auto ok = runFine(fine); !ok) return ok;
  return {};
}

Expected<RunResult> runPipeline(const std::vector<io::Session>& sessions, const RunOptions& o,
                                ProgressSink& progress) {
  if (sessions.empty()) return fail(ErrorCode::InvalidArgument, "no sessions to process");
  StagedRun run(sessions, o);
  const Stage last = o.until == Stage::Export ? Stage::Fine : o.until;
  if (auto ok = run.runUntil(last, progress); !ok) return tl::unexpected(ok.error());
  RunResult r = run.result();
  return r;
}

namespace {

// The parameters whose value differs from the default, as the project file names them.
nlohmann::json changedParameters(const RunOptions& options) {
  nlohmann::json out = nlohmann::json::array();
  const RunOptions defaults;
  for (const auto& spec : parameterSpecs()) {
    const double value = parameterValue(spec, options), standard = parameterValue(spec, defaults);
    if (value != standard)
      out.push_back(
          {{"group", spec.group}, {"name", spec.name}, {"value", value}, {"default", standard}});
  }
  return out;
}

// The final map against the surveyed checkpoints: report.json's section, and a flag when there
// are too few for an accuracy statement or the map misses some.
Expected<eval::CheckpointReport> checkMapAgainstCheckpoints(
    const std::vector<io::Session>& sessions, RunResult& r, const OutputOptions& output,
    ProgressSink& progress) {
  const auto t0 = Clock::now();
  std::erase_if(r.flags, [](const Flag& f) { return f.code.rfind("checkpoints_", 0) == 0; });
  eval::CheckpointConfig config;
  auto report = eval::evaluateCheckpoints(sessions, r.poses, output.checkpoints,
                                          io::EnuFrame(r.origin), config, progress);
  if (!report) return tl::unexpected(report.error());
  r.checkpoint_figures = report->figures;
  for (const auto& w : report->warnings) {
    r.warnings.push_back(w.message);
    r.flags.push_back({w.code, -1, -1, w.figure, "checkpoints", w.message, Stage::Export});
  }
  recordTimings(r, {threadSummed("export/checkpoints", since(t0), double(output.checkpoints.size()),
                                 "checkpoints")});
  return report;
}

}  // namespace

Expected<void> writeRunOutputs(const std::vector<io::Session>& sessions, RunResult& r,
                               const RunOptions& options, const OutputOptions& output,
                               const std::string& out_dir, ProgressSink& progress) {
  const auto t0 = Clock::now();
  const StageClock clock;
  exporter::MapExportResult parts;  // the time of every map's parts, summed
  std::error_code ec;
  std::filesystem::create_directories(out_dir + "/poses", ec);
  if (ec)
    return fail(ErrorCode::WriteFailed, "cannot create the output folder: " + ec.message(),
                out_dir);
  const io::EnuFrame frame(r.origin);
  for (size_t s = 0; s < sessions.size(); ++s)
    if (auto ok = io::writeTum(
            out_dir + "/poses/" + io::safeFileName(sessions[s].info.name) + ".txt", r.poses[s]);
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
      parts.points += result->points;
      parts.read_s += result->read_s, parts.place_s += result->place_s;
      parts.las_s += result->las_s, parts.ply_s += result->ply_s;
      if (result->points_dropped)
        r.warnings.push_back(stem + ": " + std::to_string(result->points_dropped) +
                             " points could not be projected to " + result->crs_name +
                             " or stored in the LAS coordinates, dropped");
      r.warnings.insert(r.warnings.end(), result->time_warnings.begin(),
                        result->time_warnings.end());
    }
  }
  r.timings_s["export"] = since(t0);
  const double points = double(parts.points);
  recordTimings(r, {clock.stop("export", points, "points"),
                    threadSummed("export/read_scans", parts.read_s, points, "points"),
                    threadSummed("export/place_points", parts.place_s, points, "points")});
  if (output.write_map && output.map.write_las)
    recordTimings(r, {threadSummed("export/las", parts.las_s, points, "points")});
  if (output.write_map && output.map.write_ply)
    recordTimings(r, {threadSummed("export/ply", parts.ply_s, points, "points")});
  std::vector<eval::PairOverlap> pairs;
  if (output.check_overlap && static_cast<int>(r.reached) >= static_cast<int>(Stage::SceneGraph)) {
    // The delivered map's own check: where sessions overlap, do their surfaces agree?
    const auto t1 = Clock::now();
    std::erase_if(r.flags, [](const Flag& f) { return f.stage == Stage::Export; });
    OverlapCheckConfig check;
    check.max_dz_p95_m = options.overlap_warning_m;
    pairs = runOverlapQa(sessions, r);
    for (auto& f : overlapFlags(sessions, r, pairs, check, Stage::Export)) {
      r.warnings.push_back(f.message);
      r.flags.push_back(std::move(f));
    }
    r.timings_s["overlap_check"] = since(t1);
    recordTimings(r,
                  {threadSummed("export/overlap_check", since(t1), double(pairs.size()), "pairs")});
  }
  std::optional<eval::CheckpointReport> checkpoints;
  if (!output.checkpoints.empty() && r.has_origin) {
    auto report = checkMapAgainstCheckpoints(sessions, r, output, progress);
    if (!report) return tl::unexpected(report.error());
    checkpoints = std::move(*report);
  }
  ReportExtras extras;
  extras.crs = crs;
  extras.overlap = &pairs;
  extras.checkpoints = checkpoints ? &*checkpoints : nullptr;
  extras.checkpoints_file = output.checkpoints_file;
  if (auto written = writeFileAtomically(out_dir + "/report.json",
                                         fullReportJson(sessions, r, options, extras) + "\n");
      !written)
    return written;
  return writeFileAtomically(out_dir + "/figures.json",
                             reportFiguresJson(sessions, r, pairs) + "\n");
}

std::string fullReportJson(const std::vector<io::Session>& sessions, const RunResult& r,
                           const RunOptions& options, const ReportExtras& extras) {
  auto text = nlohmann::json::parse(reportJson(sessions, r, extras.crs, peakRssMb()));
  nlohmann::json overlap = nlohmann::json::array();
  if (extras.overlap)
    for (const auto& p : *extras.overlap)
      overlap.push_back({{"session_a", sessions[size_t(p.session_a)].info.name},
                         {"session_b", sessions[size_t(p.session_b)].info.name},
                         {"area_m2", p.overlap_area_m2},
                         {"dz_mean_m", p.dz_mean_m},
                         {"dz_abs_p95_m", p.dz_abs_p95_m},
                         {"separation_mean_m", p.separation_mean_m},
                         {"separation_p95_m", p.separation_p95_m}});
  text["overlap_qa"] = std::move(overlap);
  if (extras.checkpoints)
    text["checkpoints"] = eval::checkpointJson(*extras.checkpoints, extras.checkpoints_file);
  text["parameters_changed"] = changedParameters(options);
  text["software"] = {{"version", projectVersion()}};
  for (const auto& [name, version] : coreLibraryVersions()) text["software"][name] = version;
  return text.dump(2);
}

namespace {

nlohmann::json fixSharesJson(const io::FixShares& f) {
  return {{"epochs", f.epochs},
          {"fixed_share", f.fixed},
          {"float_share", f.floating},
          {"single_share", f.single}};
}

nlohmann::json matrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a.push_back(m(i, j));
  return a;
}

}  // namespace

nlohmann::json consistencyJson(const std::vector<io::Session>& sessions,
                               const std::vector<SessionConsistency>& stats) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : stats)
    out.push_back({{"session", sessions[size_t(c.session)].info.name},
                   {"inter_loops", c.inter_loops},
                   {"loop_error_median_m", c.loop_error_m},
                   {"rtk_factors", c.rtk_factors},
                   {"rtk_whitened_rms", c.rtk_whitened_rms}});
  return out;
}

std::string rtkStatus(const RunResult& r, int s) {
  const auto& a = r.rtk[size_t(s)];
  if (!a.ok) return "none";
  const auto& dropped = r.rtk_dropped_by_coarse;
  if (std::find(dropped.begin(), dropped.end(), s) != dropped.end()) return "rtk_rejected";
  if (r.rtk_bias_by_coarse.count(s)) return "rtk_bias_corrected";
  if (a.rejected) return a.forced ? "rtk_forced" : "rtk_rejected";
  return a.check.suspect ? "suspect" : "ok";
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
        {"rtk_to_scene_rmse_m", a.ok ? a.residual_rmse_m : 0.0},
        {"rtk_fixes", fixSharesJson(io::fixShares(sessions[s].rtk))}};
    if (a.ok) {
      e["time_offset_s"] = a.offset_s;
      e["time_offset_dtw_s"] = a.offset_dtw_s;
      e["time_offset_refined_s"] = a.offset_refined_s;
      e["time_offset_sigma_s"] = a.offset_sigma_s;
      e["clock_search"] = clockEvidenceJson(a.clock);
      e["rtk_check"] = selfCheckJson(a.check);
      e["gp"] = {{"length_s", a.gp.hyper.length_s},
                 {"sigma_f_m", a.gp.hyper.sigma_f_m},
                 {"lambda", a.gp.hyper.lambda},
                 {"log_likelihood", a.gp.log_likelihood}};
    } else {
      e["time_offset_s"] = nullptr;
    }
    e["rtk_status"] = rtkStatus(r, int(s));
    nlohmann::json codes = nlohmann::json::array();
    for (const Flag* f : r.flagsOf(int(s))) codes.push_back(f->code);
    e["flags"] = codes;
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
                           {"consistency", consistencyJson(sessions, scene.consistency)},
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
                          {"user_accepted", l.forced && !l.manual},
                          {"votes", l.votes},
                          {"consistent_pairs", l.consistent_pairs},
                          {"plane_overlap", l.plane_overlap},
                          {"icp_fitness", l.icp_fitness},
                          {"icp_rmse_m", l.icp_rmse_m},
                          {"odometry_disagreement_m", l.odometry_disagreement_m},
                          {"ransac_residual_m", l.ransac_residual_m},
                          {"local_disagreement_m", l.local_disagreement_m},
                          {"rtk_disagreement_m", l.rtk_disagreement_m},
                          {"tilt_deg", l.tilt_deg},
                          {"T_a_b", matrixJson(l.T_a_b.matrix())}});
  }
  j["loop_statistics"] = {{"keyframes", sg.keyframes.keyframes.size()},
                          {"candidates", sg.stats.candidates},
                          {"descriptor_verified", sg.stats.descriptor_verified},
                          {"icp_verified", sg.stats.icp_verified},
                          {"descriptor_ms_per_keyframe", sg.keyframes.descriptor_ms_per_keyframe},
                          {"retrieval_ms_per_query", sg.stats.retrieval_ms_per_query},
                          {"icp_ms_per_loop", sg.stats.icp_ms_per_loop}};
  j["root_frame_refinement"] = {{"enabled", !sg.graph.T_root_keyframe.empty()},
                                {"scenes_refined", sg.root_frame.scenes_refined},
                                {"loops_used", sg.root_frame.loops_used},
                                {"loops_dropped", sg.root_frame.loops_dropped},
                                {"iterations", sg.root_frame.iterations},
                                {"seconds", sg.root_frame.seconds}};
  j["flags"] = nlohmann::json::array();
  for (const auto& f : r.flags)
    j["flags"].push_back(
        {{"code", f.code},
         {"session",
          f.session >= 0 ? nlohmann::json(sessions[size_t(f.session)].info.name) : nullptr},
         {"other_session", f.other_session >= 0
                               ? nlohmann::json(sessions[size_t(f.other_session)].info.name)
                               : nullptr},
         {"figure", f.figure},
         {"unit", f.unit},
         {"stage", stageName(f.stage)},
         {"message", f.message}});
  j["timings_s"] = nlohmann::json::object();
  for (const auto& [k, v] : r.timings_s) j["timings_s"][k] = v;
  j["stage_timings"] = nlohmann::json::array();
  for (const auto& t : r.stage_timings)
    j["stage_timings"].push_back({{"name", t.name},
                                  {"wall_s", t.wall_s},
                                  {"cpu_s", t.cpu_s},
                                  {"cpu_per_wall", t.parallelism()},
                                  {"items", t.items},
                                  {"unit", t.unit},
                                  {"items_per_s", t.itemsPerSecond()},
                                  {"summed_over_threads", t.summed_over_threads}});
  j["peak_rss_mb"] = peak_rss_mb;
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

}  // namespace umf::pipeline
