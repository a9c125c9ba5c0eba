// StagedRun, one member function per stage and per user decision (~690 lines). The solvers'
// problems and checks live in scene_problem.cpp, the outputs in run_outputs.cpp and
// report.json in report_json.cpp; what is left here is the class whose state they change.
#include "pipeline/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/memory.h"
#include "pipeline/rtk_cache.h"
#include "pipeline/scene_graph_cache.h"
#include "pipeline/scene_problem.h"

namespace umf::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

void eraseTimingsAfter(RunResult& r, Stage stage) {
  std::erase_if(r.stage_timings, [&](const StageTiming& t) { return stageOfTiming(t) > stage; });
}

}  // namespace

Expected<Stage> parseStage(const std::string& name) {
  for (Stage s :
       {Stage::Import, Stage::SceneGraph, Stage::Rtk, Stage::Coarse, Stage::Fine, Stage::Export})
    if (name == stageName(s)) return s;
  return fail(ErrorCode::InvalidArgument,
              "unknown stage '" + name + "' (import, scene_graph, rtk, coarse, fine, export)");
}

Stage previousStage(Stage s) {
  switch (s) {
    case Stage::Import:
    case Stage::SceneGraph:
      return Stage::Import;
    case Stage::Rtk:
      return Stage::SceneGraph;
    case Stage::Coarse:
      return Stage::Rtk;
    case Stage::Fine:
      return Stage::Coarse;
    case Stage::Export:
      return Stage::Fine;
  }
  return Stage::Import;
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

// Adds `entries`, each replacing an earlier entry of the same name (a re-run step).
void recordTimings(RunResult& r, const StageTimings& entries) {
  for (const auto& t : entries) {
    std::erase_if(r.stage_timings, [&](const StageTiming& old) { return old.name == t.name; });
    r.stage_timings.push_back(t);
  }
}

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
    const Stage before = previousStage(changed);
    if (result_.reached > before) resetTo(before);
  }
}

void StagedRun::resetTo(Stage stage) {
  const auto& sessions = *sessions_;
  if (stage == Stage::Import) {
    RunResult r;
    const auto origin = runOrigin(sessions, options_);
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
  if (result_.reached <= stage) return;
  auto& r = result_;
  eraseTimingsAfter(r, stage);
  std::erase_if(r.flags, [&](const Flag& f) { return f.stage > stage; });
  if (stage <= Stage::Rtk)
    r.rtk_dropped_by_coarse.clear(), r.rtk_bias_by_coarse.clear(), r.unheld_spans.clear(),
        r.clock_corrections_by_coarse.clear();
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
  if (stage <= Stage::Rtk) {
    for (auto& scene : r.scenes)
      scene.coarse = {}, scene.consistency.clear(), scene.keyframes.clear();
    r.coarse_poses = r.initial_poses;
  }
  for (auto& scene : r.scenes) scene.fine.clear();
  r.poses = stage >= Stage::Coarse ? r.coarse_poses : r.initial_poses;
  if (stage < Stage::Coarse) fine_.reset();
  if (fine_) {  // back to the coarse result: fresh steppers
    for (size_t k = 0; k < r.scenes.size(); ++k)
      fine_->steppers[k] = std::make_unique<optim::FineStepper>(
          fine_->problems[k], r.scenes[k].coarse.keyframe_poses, options_.fine, fineGraphConfig(k));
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
  if (r.reached < Stage::SceneGraph) return 0.0;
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

rtk::TimeAlignmentConfig ownFrameConfig(const RunOptions& options) {
  rtk::TimeAlignmentConfig config = options.rtk;
  config.estimate_offset = true, config.nominal_offset_s = 0.0;
  return config;
}

graph::SceneGraphConfig sceneGraphConfig(const RunOptions& options) {
  graph::SceneGraphConfig config = options.scene_graph;
  config.graph.rtk_gate = config.graph.rtk_gate && options.use_rtk;  // LiDAR-only: no RTK
  config.proposals.enabled = config.proposals.enabled && options.use_rtk;
  config.rtk_alignment = ownFrameConfig(options);
  return config;
}

std::optional<io::Geodetic> runOrigin(const std::vector<io::Session>& sessions,
                                      const RunOptions& options) {
  return options.enu_origin ? options.enu_origin : io::defaultProjectOrigin(sessions);
}

rtk::TimeAlignmentConfig StagedRun::ownFrameConfig() const {
  return pipeline::ownFrameConfig(options_);
}

void StagedRun::alignOwnFrames(ProgressSink& progress) {
  auto& r = result_;
  const auto& sessions = *sessions_;
  const auto config = ownFrameConfig();
  if (!options_.use_rtk || !r.has_origin) {
    r.own_rtk = {};
    return;
  }
  if (r.own_rtk.matches(config, r.origin, sessions.size())) return;  // sessions and RTK unchanged
  const auto* given = options_.precomputed_own_rtk;
  if (given && given->matches(config, r.origin, sessions.size())) {
    r.own_rtk = *given;
    return;
  }
  if (options_.precomputed_scene_graph) {  // the RTK stage aligns in the root frame instead
    r.own_rtk = {};
    return;
  }
  const StageClock clock;
  r.own_rtk = alignOwnFramesCached(sessions, r.origin, config, options_.rtk_cache_dir, progress);
  if (progress.cancelled()) r.own_rtk = {};  // incomplete: never kept as if it were whole
  recordTimings(r, {clock.stop("scene_graph/own_frame_rtk", double(sessions.size()), "sessions")});
}

Expected<void> StagedRun::runSceneGraph(ProgressSink& progress) {
  // The own-frame RTK alignment depends on the sessions and the RTK options only: a new scene
  // graph keeps it.
  auto own_rtk = std::move(result_.own_rtk);
  resetTo(Stage::Import);
  result_.own_rtk = std::move(own_rtk);
  const auto& sessions = *sessions_;
  auto& r = result_;
  if (sessions.empty()) return fail(ErrorCode::InvalidArgument, "no sessions to process");
  const auto t0 = Clock::now();
  const StageClock clock;
  if (options_.precomputed_scene_graph) {
    alignOwnFrames(progress);
    r.scene_graph = *options_.precomputed_scene_graph;
    reresolve();
  } else {
    const graph::SceneGraphConfig config = sceneGraphConfig(options_);
    ProgressSink own_progress = progress.child(0.0, 0.05);
    if (config.graph.rtk_gate || config.proposals.enabled) alignOwnFrames(own_progress);
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
    ProgressSink graph_progress = progress.child(0.05, 1.0);
    const rtk::OwnFrameRtk* own = r.own_rtk.computed ? &r.own_rtk : nullptr;
    if (auto cached = sceneGraphFromWorkflow(graph_progress, own)) {
      r.scene_graph = std::move(*cached);
    } else {
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
      auto sg =
          graph::buildSceneGraph(sessions, config, options_.loop_overrides, graph_progress, own);
      if (!sg) return tl::unexpected(sg.error());
      r.scene_graph = std::move(*sg);
    }
  }
  if (!options_.manual_loops.empty()) {
    addManualLoops();
    reresolve();
  }
  releaseDescriptors();
  r.timings_s["scene_graph"] = secondsSince(t0);
  // resetTo(Import) cleared the timings but for the own-frame alignment's (if it ran): the
  // stage's total goes first, its parts after it.
  StageTimings own_frame = std::move(r.stage_timings);
  r.stage_timings.clear();
  recordTimings(r, {clock.stop("scene_graph", double(r.scene_graph.keyframes.keyframes.size()),
                               "keyframes")});
  recordTimings(r, own_frame);
  recordTimings(r, r.scene_graph.timings);
  adoptSceneGraph();
  return {};
}

// Nothing after the loop search reads the keyframes' BTC descriptors (a loop is re-verified,
// and a manual one verified, by ICP on the submap clouds), and at survey scale they are a
// quarter of the run's memory: dropped once the scene graph is resolved.
void StagedRun::releaseDescriptors() {
  for (auto& kf : result_.scene_graph.keyframes.keyframes) kf.descriptor = {};
  releaseFreeMemory();
}

// The scene graph the batch workflow's prepare and verify-loops steps left in the cache for
// these sessions and options (the same as computing it, in a fraction of the time); nothing
// when there is none, or it is unreadable (a warning says so: it is computed here instead).
std::optional<graph::SceneGraphResult> StagedRun::sceneGraphFromWorkflow(
    ProgressSink& progress, const rtk::OwnFrameRtk* own_rtk) {
  if (!options_.reuse_workflow_scene_graph) return std::nullopt;
  const StageClock clock;
  auto cached = cachedSceneGraph(*sessions_, options_, options_.rtk_cache_dir, own_rtk, progress);
  if (!cached) return std::nullopt;
  if (!*cached) {
    if (cached->error().code != ErrorCode::Cancelled)
      result_.warnings.push_back("the workflow cache's scene graph is unreadable (" +
                                 cached->error().describe() + "): computed here instead");
    return std::nullopt;
  }
  auto sg = std::move(**cached);
  sg.timings.insert(sg.timings.begin(),
                    clock.stop("scene_graph/from_workflow_cache",
                               double(sg.keyframes.keyframes.size()), "keyframes"));
  return sg;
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
  if (result_.reached < Stage::SceneGraph) return {};
  addManualLoops();
  reresolve();
  adoptSceneGraph();
  return {};
}

Expected<void> StagedRun::reverifyLoops(const std::vector<size_t>& indices,
                                        ProgressSink& progress) {
  if (result_.reached < Stage::SceneGraph)
    return fail(ErrorCode::InvalidArgument, "no scene graph yet: run it first");
  auto& sg = result_.scene_graph;
  for (size_t k = 0; k < indices.size(); ++k) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "re-verification cancelled");
    const size_t i = indices[k];
    if (i >= sg.loops.size())
      return fail(ErrorCode::InvalidArgument, "no loop " + std::to_string(i));
    progress.report(double(k) / double(indices.size()), "ICP re-verification");
    const graph::Loop old = sg.loops[i];
    graph::Loop fresh =
        graph::verifyLoop(sg.keyframes, old.kf_a, old.kf_b, old.T_a_b_guess,
                          options_.scene_graph.loops, old.rtk_proposed, old.plane_overlap);
    fresh.votes = old.votes, fresh.consistent_pairs = old.consistent_pairs;
    fresh.manual = old.manual, fresh.query_kf = old.query_kf;
    sg.loops[i] = std::move(fresh);
  }
  reresolve();
  adoptSceneGraph();
  return {};
}

// Session s's own-frame alignment was made with the same options and origin: the RTK stage then
// only moves that result into the root frame.
bool StagedRun::reusableOwnRtk(size_t s, const rtk::TimeAlignmentConfig& config) const {
  const auto& own = result_.own_rtk;
  return config.estimate_offset && own.matches(config, result_.origin, sessions_->size()) &&
         own.sessions[s].ok && s < result_.scene_graph.graph.T_root_odom.size();
}

Expected<void> StagedRun::runRtk(ProgressSink& progress) {
  if (result_.reached < Stage::SceneGraph)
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
                     ? rtk::reframeRtk(r.own_rtk.sessions[s],
                                       startWindowFrameChange(sessions[s].poses, root_poses[s],
                                                              r.own_rtk.sessions[s], rc,
                                                              r.scene_graph.graph.T_root_odom[s]))
                     : rtk::alignSessionRtk({sessions[s].info.name, root_poses[s], sessions[s].rtk},
                                            frame, rc, progress);
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "RTK alignment cancelled");
      if (const auto fault = options_.injected_clock_error_s.find(int(s));
          fault != options_.injected_clock_error_s.end() && r.rtk[s].ok)
        r.rtk[s] = withClockError({sessions[s].info.name, root_poses[s], sessions[s].rtk}, frame,
                                  rc, r.rtk[s].offset_s + fault->second, r.rtk[s].offset_sigma_s);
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
  r.timings_s["rtk"] = secondsSince(t0);
  recordTimings(r, {clock.stop("rtk", double(sessions.size()), "sessions")});
  r.reached = Stage::Rtk;
  return {};
}

double RunResult::finalClockOffset(int s) const {
  const auto correction = clock_corrections_by_coarse.find(s);
  return rtk[size_t(s)].offset_s +
         (correction != clock_corrections_by_coarse.end() ? correction->second : 0.0);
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
  a.offset_uncertain = !a.rejected && (a.offset_sigma_s > max_sigma_s || along_m > max_along_m);
  if (a.offset_uncertain) {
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
    auto without = sceneProblem(*sessions_, r, r.scenes[k], options_.use_rtk,
                                options_.fixed_sessions, keyframes);
    const auto solved = optim::optimizeCoarse(without, coarseConfig(k), progress);
    optim::applyClockCorrections(solved, without);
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

void StagedRun::checkHeldSpans(size_t k) {
  auto& r = result_;
  const auto& scene = r.scenes[k];
  if (!options_.use_rtk || !scene.georeferenced) return;
  const auto held = heldScans(*sessions_, r, scene, options_.use_rtk);
  r.unheld_spans.resize(sessions_->size());
  for (int s : scene.sessions) {
    const auto& session = (*sessions_)[size_t(s)];
    auto& spans = r.unheld_spans[size_t(s)];
    spans = eval::unheldSpans(session.poses, r.coarse_poses[size_t(s)], held[size_t(s)]);
    const auto worst = std::max_element(spans.begin(), spans.end(),
                                        [](const eval::UnheldSpan& a, const eval::UnheldSpan& b) {
                                          return a.predicted_error_m < b.predicted_error_m;
                                        });
    if (worst == spans.end() || worst->predicted_error_m <= options_.max_unheld_error_m) continue;
    const double t0 = session.poses.front().t_s;
    char text[400];
    std::snprintf(
        text, sizeof text,
        "%s: %.1f s of its track (%.1f–%.1f s, %.0f m flown) is held by no fixed RTK and no "
        "loop to a held session; measured where it is held, its odometry drifts "
        "%.2f m over %.0f m%s (limit %.2f m): the map there may be off by that much",
        session.info.name.c_str(), worst->end_s - worst->start_s, worst->start_s - t0,
        worst->end_s - t0, worst->length_m, worst->predicted_error_m, worst->length_m,
        worst->extrapolated ? " (scaled up from shorter stretches)" : "",
        options_.max_unheld_error_m);
    raiseFlag({"weakly_held", s, -1, worst->predicted_error_m, "m", text, Stage::Coarse});
  }
}

void StagedRun::recordClockCorrections(size_t k, const optim::Problem& problem) {
  const auto& step = result_.scenes[k].coarse;
  const double bound = options_.coarse.max_clock_correction_s;
  for (size_t t = 0; t < problem.tracks.size() && t < step.clock_estimated.size(); ++t) {
    if (!step.clock_estimated[t]) continue;
    const int s = problem.tracks[t].session;
    const double correction = problem.tracks[t].clock_correction_s;
    result_.clock_corrections_by_coarse[s] = correction;
    if (std::abs(correction) < 0.95 * bound) continue;
    char text[300];
    std::snprintf(text, sizeof text,
                  "%s: the coarse graph moved the clock offset by %.0f ms, to its bound of "
                  "%.0f ms: the RTK stage's offset is further off than the graph can correct",
                  (*sessions_)[size_t(s)].info.name.c_str(), 1e3 * correction, 1e3 * bound);
    raiseFlag(
        {"clock_offset_uncertain", s, -1, 1e3 * std::abs(correction), "ms", text, Stage::Coarse});
  }
}

optim::CoarseConfig StagedRun::coarseConfig(size_t scene) const {
  optim::CoarseConfig cc = options_.coarse;
  cc.use_rtk = options_.use_rtk && result_.scenes[scene].georeferenced;
  return cc;
}

optim::CoarseConfig StagedRun::fineGraphConfig(size_t scene) const {
  optim::CoarseConfig graph = coarseConfig(scene);
  graph.estimate_clock_correction = false;  // held at the coarse graph's
  graph.rtk_fixed_correlation_s = options_.fine.rtk_fixed_correlation_s;
  return graph;
}

Expected<void> StagedRun::runCoarse(ProgressSink& progress) {
  if (result_.reached < Stage::Rtk)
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
    auto sub = progress.child(double(k) / double(r.scenes.size()),
                              double(k + 1) / double(r.scenes.size()));
    scene.coarse = optim::optimizeCoarse(state->problems.back(), coarseConfig(k), sub);
    optim::applyClockCorrections(scene.coarse, state->problems.back());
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
        optim::applyClockCorrections(scene.coarse, state->problems.back());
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
    if (scene.coarse.ok) recordClockCorrections(k, state->problems.back());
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
    if (scene.coarse.ok) checkHeldSpans(k);
  }
  for (size_t k = 0; k < r.scenes.size(); ++k)
    state->steppers.push_back(std::make_unique<optim::FineStepper>(
        state->problems[k], r.scenes[k].coarse.keyframe_poses, options_.fine, fineGraphConfig(k)));
  fine_ = std::move(state);
  r.poses = r.coarse_poses;
  r.timings_s["coarse"] = secondsSince(t0);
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
    auto sub = progress.child(double(k) / double(r.scenes.size()),
                              double(k + 1) / double(r.scenes.size()));
    auto step = stepper.step(sub);
    if (step.cancelled) return fail(ErrorCode::Cancelled, "fine step cancelled; poses kept");
    r.scenes[k].fine.push_back(std::move(step));
    iteration = std::max(iteration, r.scenes[k].fine.size());
    applyScenePoses(fine_->problems[k], stepper.poses(), r.poses);
  }
  r.timings_s["fine"] += secondsSince(t0);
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
  const auto at_least = [&](Stage s) { return result_.reached >= s; };
  const double share_sg = at_least(Stage::SceneGraph) ? 0.0 : 0.45;
  auto sg = progress.child(0.0, share_sg);
  if (stage >= Stage::SceneGraph && !at_least(Stage::SceneGraph))
    if (auto ok = runSceneGraph(sg); !ok) return ok;
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "cancelled after the scene graph");
  auto rtk = progress.child(share_sg, share_sg + 0.1);
  if (stage >= Stage::Rtk && !at_least(Stage::Rtk))
    if (auto ok = runRtk(rtk); !ok) return ok;
  auto coarse = progress.child(share_sg + 0.1, share_sg + 0.2);
  if (stage >= Stage::Coarse && !at_least(Stage::Coarse))
    if (auto ok = runCoarse(coarse); !ok) return ok;
  auto fine = progress.child(share_sg + 0.2, 1.0);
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
  return std::move(run).takeResult();
}
}  // namespace umf::pipeline
