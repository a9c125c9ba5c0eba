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

// Where a loop's relative position and the one the poses give differ (m).
double loopDisagreement(const optim::LoopConstraint& loop,
                        const std::vector<Eigen::Isometry3d>& poses) {
  const Eigen::Isometry3d placed = poses[loop.a].inverse() * poses[loop.b];
  return (placed.translation() - loop.T_a_b.translation()).norm();
}

// Plain least squares; while the solution misses a loop by more than the gate, the loop it
// misses most is left out and the rest solved again (a wrong loop drags its neighbours past
// the gate too, so only the worst goes each round). Not the coarse stage's Cauchy loss: from
// the rigid placement the loops are metres off, tens of their σ (ICP Hessians), where Cauchy
// all but ignores them (test_root_frame: 4.2 m -> 0.41 m with it, 0.04 m without; farmland,
// whose flat-field loops are 0.4–1.2 m off the truth at a claimed σ of 5 cm: 0.92 -> 0.90 m
// with it, 0.46 m without).
optim::StepResult closeLoops(optim::Problem problem, const optim::CoarseConfig& config,
                             double gate_m, size_t& dropped) {
  constexpr int kMaxDropped = 10;
  optim::CoarseConfig plain = config;
  plain.loop_cauchy = 0.0;
  const std::vector<Eigen::Isometry3d> start = problem.keyframe_poses;
  optim::StepResult step;
  int iterations = 0;
  for (int round = 0; round <= kMaxDropped; ++round) {
    problem.keyframe_poses = start;
    step = optim::optimizeCoarse(problem, plain);
    iterations += step.iterations;
    if (!step.ok || problem.loops.size() < 2) break;
    auto worst = problem.loops.end();
    double worst_m = gate_m;
    for (auto it = problem.loops.begin(); it != problem.loops.end(); ++it)
      if (const double d = loopDisagreement(*it, step.keyframe_poses); d > worst_m)
        worst_m = d, worst = it;
    if (worst == problem.loops.end() || round == kMaxDropped) break;
    problem.loops.erase(worst);
    ++dropped;
  }
  step.iterations = iterations;
  return step;
}

}  // namespace

std::vector<Eigen::Isometry3d> refineRootFrame(const KeyframeSet& set,
                                               const std::vector<Loop>& loops,
                                               const SessionGraph& graph, int max_iterations,
                                               double gate_m, RootFrameStatistics* statistics) {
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
    size_t dropped = 0;
    const auto step = closeLoops(pg.problem, config, gate_m, dropped);
    if (!step.ok) continue;  // keep the rigid placement
    for (size_t k = 0; k < pg.global.size(); ++k) out[pg.global[k]] = step.keyframe_poses[k];
    ++stats.scenes_refined, stats.loops_used += pg.problem.loops.size() - dropped;
    stats.loops_dropped += dropped;
    stats.iterations += step.iterations;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (statistics) *statistics = stats;
  return out;
}

}  // namespace umf::graph
