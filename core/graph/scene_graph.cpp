#include "graph/scene_graph.h"

#include <chrono>

namespace umf::graph {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::string> isolationWarnings(const std::vector<int>& ids,
                                           const std::vector<std::string>& names,
                                           const SessionGraph& g) {
  std::vector<std::string> out;
  if (ids.size() < 2) return out;
  for (const auto& scene : g.scenes)
    if (scene.sessions.size() == 1)
      out.push_back(names[size_t(scene.root)] +
                    ": overlaps no other session (no verified loop); it forms scene " +
                    std::to_string(scene.id) + " on its own");
  return out;
}

}  // namespace

Trajectory SceneGraphResult::rootPoses(const io::Session& session, int s) const {
  Trajectory out = session.poses;
  for (auto& p : out) p.T_world_body = graph.T_root_odom[size_t(s)] * p.T_world_body;
  return out;
}

Expected<SceneGraphResult> buildSceneGraph(const std::vector<io::Session>& sessions,
                                           const SceneGraphConfig& c,
                                           const std::vector<LoopOverride>& overrides,
                                           ProgressSink& progress) {
  SceneGraphResult r;
  auto t0 = std::chrono::steady_clock::now();
  ProgressSink kf_progress([&](double f, const std::string& m) { progress.report(0.7 * f, m); });
  auto keyframes = buildKeyframes(sessions, c.keyframes, c.btc, kf_progress);
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
  if (!keyframes) return tl::unexpected(keyframes.error());
  r.keyframes = std::move(*keyframes);
  r.keyframes_s = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  ProgressSink loop_progress([&](double f, const std::string& m) {
    progress.report(0.7 + 0.3 * f, m);
    if (progress.cancelled()) loop_progress.cancel();
  });
  auto detection = detectLoops(r.keyframes, c.btc, c.loops, loop_progress);
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
  r.loops = std::move(detection.loops);
  r.stats = detection.stats;
  r.loops_s = secondsSince(t0);
  std::vector<int> ids;
  for (const auto& s : sessions) ids.push_back(s.info.id);
  reresolveSceneGraph(r, ids, overrides, c.graph);
  std::vector<std::string> names;
  for (const auto& s : sessions) names.push_back(s.info.name);
  r.warnings = r.keyframes.warnings;
  for (auto& w : isolationWarnings(ids, names, r.graph)) r.warnings.push_back(w);
  progress.report(1.0, "scene graph built");
  return r;
}

void reresolveSceneGraph(SceneGraphResult& r, const std::vector<int>& ids,
                         const std::vector<LoopOverride>& overrides, const SessionGraphConfig& c) {
  r.graph = buildSessionGraph(r.keyframes, r.loops, ids, overrides, c);
}

}  // namespace umf::graph
