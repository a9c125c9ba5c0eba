#include "graph/root_frame.h"

#include <chrono>
#include <map>

#include "optim/pose_graph.h"

namespace umf::graph {
namespace {

// One scene's pose graph: its sessions' keyframes as tracks (the keyframe poses stand in for
// the scans, so consecutive keyframes give the odometry factors) and its accepted loops.
struct ScenePoseGraph {
  optim::Problem problem;
  std::vector<Trajectory> keyframe_odometry;  ///< per track: its keyframes' odometry poses
  std::vector<size_t> global;                 ///< problem keyframe -> global keyframe
};

ScenePoseGraph scenePoseGraph(const KeyframeSet& set, const std::vector<Loop>& loops,
                              const SessionGraph& graph, const Scene& scene) {
  ScenePoseGraph out;
  out.keyframe_odometry.reserve(scene.sessions.size());  // tracks point into it
  std::map<size_t, size_t> local;
  for (int s : scene.sessions) {
    Trajectory odometry;
    optim::Track track;
    track.session = s;
    for (size_t g : set.by_session[size_t(s)]) {
      const auto& kf = set.keyframes[g];
      track.keyframe_scans.push_back(odometry.size());
      track.keyframes.push_back(out.problem.keyframe_poses.size());
      odometry.push_back({kf.t_s, kf.T_odom_body});
      local[g] = out.problem.keyframe_poses.size();
      out.global.push_back(g);
      out.problem.keyframe_poses.push_back(graph.T_root_odom[size_t(s)] * kf.T_odom_body);
    }
    out.keyframe_odometry.push_back(std::move(odometry));
    track.odometry = &out.keyframe_odometry.back();
    out.problem.tracks.push_back(std::move(track));
  }
  for (const auto& loop : loops) {
    if (!loop.accepted) continue;
    const auto a = local.find(loop.kf_a), b = local.find(loop.kf_b);
    if (a != local.end() && b != local.end())
      out.problem.loops.push_back({a->second, b->second, loop.T_a_b, loop.information});
  }
  return out;
}

// Two passes. From the rigid placement the loops are metres off, tens of their σ (ICP
// Hessians), where the coarse stage's Cauchy loss would all but ignore them and close 90 % of
// the gap at best (test_root_frame: 4.2 m -> 0.41 m). The loops have passed RANSAC and the
// gates, so the first pass trusts them (plain least squares); the second, with the Cauchy
// loss, starts where the loops agree and lets one that still disagrees with the others go.
optim::StepResult closeLoops(optim::Problem problem, optim::CoarseConfig config) {
  const double cauchy = config.loop_cauchy;
  config.loop_cauchy = 0.0;
  const auto trusting = optim::optimizeCoarse(problem, config);
  if (!trusting.ok) return trusting;
  problem.keyframe_poses = trusting.keyframe_poses;
  config.loop_cauchy = cauchy;
  auto robust = optim::optimizeCoarse(problem, config);
  robust.iterations += trusting.iterations;
  return robust;
}

}  // namespace

std::vector<Eigen::Isometry3d> refineRootFrame(const KeyframeSet& set,
                                               const std::vector<Loop>& loops,
                                               const SessionGraph& graph, int max_iterations,
                                               RootFrameStatistics* statistics) {
  const auto t0 = std::chrono::steady_clock::now();
  RootFrameStatistics stats;
  std::vector<Eigen::Isometry3d> out(set.keyframes.size());
  for (size_t g = 0; g < set.keyframes.size(); ++g) {
    const auto& kf = set.keyframes[g];
    out[g] = graph.T_root_odom[size_t(kf.session)] * kf.T_odom_body;
  }
  optim::CoarseConfig config;  // the coarse stage's odometry and loop weights, without RTK
  config.use_rtk = false;
  config.max_iterations = max_iterations;

  for (const auto& scene : graph.scenes) {
    const ScenePoseGraph pg = scenePoseGraph(set, loops, graph, scene);
    if (pg.problem.loops.empty()) continue;  // nothing to bend the sessions with
    // The root comes first in BFS order, so its first keyframe is the one held constant.
    const auto step = closeLoops(pg.problem, config);
    if (!step.ok) continue;  // keep the rigid placement
    for (size_t k = 0; k < pg.global.size(); ++k) out[pg.global[k]] = step.keyframe_poses[k];
    ++stats.scenes_refined, stats.loops_used += pg.problem.loops.size();
    stats.iterations += step.iterations;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (statistics) *statistics = stats;
  return out;
}

}  // namespace umf::graph
