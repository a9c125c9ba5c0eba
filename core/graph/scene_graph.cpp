#include "graph/scene_graph.h"

#include <oneapi/tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>

#include "common/memory.h"
#include "common/rigid_align.h"
#include "optim/pose_graph.h"
#include "rtk/time_alignment.h"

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

// For each keyframe of session i placed by RTK, the nearest of session j's within radius_m
// (horizontally), unless that pair is tried already.
std::vector<std::pair<size_t, size_t>> nearestPairs(
    const KeyframeSet& set, const RtkPrior& placement, size_t i, size_t j, double radius_m,
    const std::set<std::pair<size_t, size_t>>& tried) {
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t a : set.by_session[i]) {
    if (!placement.T_enu_keyframe[a]) continue;
    size_t best = SIZE_MAX;
    double best_d = radius_m;
    for (size_t b : set.by_session[j]) {
      if (!placement.T_enu_keyframe[b]) continue;
      const Eigen::Vector3d d =
          placement.T_enu_keyframe[a]->translation() - placement.T_enu_keyframe[b]->translation();
      if (d.head<2>().norm() < best_d) best_d = d.head<2>().norm(), best = b;
    }
    if (best != SIZE_MAX && !tried.count(std::minmax(a, best))) pairs.push_back({a, best});
  }
  return pairs;
}

}  // namespace

std::vector<std::pair<size_t, size_t>> proposalPairs(const KeyframeSet& set,
                                                     const std::vector<Loop>& loops,
                                                     const RtkPrior& placement,
                                                     const SceneGraphConfig& config) {
  const RtkProposalConfig& c = config.proposals;
  // A loop ICP verified but the RTK gate will reject does not connect its sessions: in a
  // forest ICP "verifies" tree crowns hundreds of metres off (random-2026-26: 19 such loops,
  // beside two right ones too few for RANSAC, kept any proposal from being made).
  auto holds = [&](const Loop& l) {
    return l.verified &&
           !(config.graph.rtk_gate && checkAgainstRtk(set, l, placement, config.graph).rejects());
  };
  const size_t sessions = set.by_session.size();
  std::vector<std::vector<int>> verified(sessions, std::vector<int>(sessions, 0));
  for (const auto& l : loops)
    if (l.kind == LoopKind::Inter && holds(l))
      ++verified[size_t(l.session_a)][size_t(l.session_b)],
          ++verified[size_t(l.session_b)][size_t(l.session_a)];
  // Keyframe pairs the descriptor already verified: a proposal there would double the loop.
  // (One it tried and ICP rejected is still proposed: the RTK guess may converge.)
  std::set<std::pair<size_t, size_t>> tried;
  for (const auto& l : loops)
    if (holds(l)) tried.insert(std::minmax(l.kf_a, l.kf_b));
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = 0; i < sessions; ++i)
    for (size_t j = i + 1; j < sessions; ++j) {
      if (verified[i][j] >= c.below_loops) continue;
      auto pair_list = nearestPairs(set, placement, i, j, c.radius_m, tried);
      // Parallel strips flown tens of metres apart share much of their footprints, yet no
      // keyframes come within radius_m (random-2026-23: 44 m at 81 m height).
      if (pair_list.empty() && c.wide_radius_m > c.radius_m)
        pair_list = nearestPairs(set, placement, i, j, c.wide_radius_m, tried);
      const size_t n = pair_list.size(), keep = std::min(n, size_t(std::max(0, c.per_pair)));
      for (size_t k = 0; k < keep; ++k) out.push_back(pair_list[k * n / keep]);
    }
  return out;
}

namespace {

std::vector<Loop> verifyProposals(const KeyframeSet& set, const RtkPrior& placement,
                                  const std::vector<std::pair<size_t, size_t>>& pairs,
                                  const LoopConfig& c, ProgressSink& progress) {
  std::vector<Loop> out(pairs.size());
  std::atomic<size_t> done{0};
  std::mutex report_mutex;
  oneapi::tbb::parallel_for(size_t(0), pairs.size(), [&](size_t k) {
    if (progress.cancelled()) return;
    const auto [a, b] = pairs[k];
    const Eigen::Isometry3d guess =
        placement.T_enu_keyframe[a]->inverse() * *placement.T_enu_keyframe[b];
    out[k] = verifyLoop(set, a, b, guess, c, /*rtk_proposed=*/true);
    const size_t d = ++done;
    std::lock_guard lock(report_mutex);
    progress.report(double(d) / double(pairs.size()), "ICP on RTK-proposed loops");
  });
  return out;
}

}  // namespace

// In the own-frame alignment's ENU frame (its clock offset and GP are the RTK stage's too): the
// whole flight fitted to the RTK-fixed predictions is off by the odometry's drift (8–12 m where
// airfield's sessions meet), a keyframe's local fit by centimetres where RTK is fixed. The
// user's forcing a rejected session's RTK in applies to the georeference and the coarse graph,
// not to this gate.
RtkPrior rtkPlacements(const std::vector<io::Session>& sessions, const KeyframeSet& set,
                       double local_window_s, const std::vector<rtk::SessionRtkResult>& own_rtk) {
  RtkPrior out;
  out.T_enu_odom.resize(sessions.size());
  out.gates.assign(sessions.size(), 0);
  out.T_enu_keyframe.resize(set.keyframes.size());
  oneapi::tbb::parallel_for(size_t(0), sessions.size(), [&](size_t s) {
    if (s >= own_rtk.size() || !own_rtk[s].ok) return;
    // RTK its self-check rejected vetoes no loop: on island (seed 5) a wrong clock offset
    // placed flight-04 120 m off and the gate threw out its 201 verified loops.
    out.gates[s] = !own_rtk[s].rejected;
    const auto& poses = sessions[s].poses;
    const auto& a = own_rtk[s];
    auto usable = [&](size_t i) {
      const auto& p = a.predictions[i];
      return p.valid && !p.in_gap && p.fix == io::FixType::RtkFixed;
    };
    auto fit = [&](double t0, double t1) -> std::optional<Eigen::Isometry3d> {
      std::vector<Eigen::Vector3d> odometry, rtk;
      for (size_t i = 0; i < poses.size(); ++i)
        if (poses[i].t_s >= t0 && poses[i].t_s <= t1 && usable(i))
          odometry.push_back(poses[i].T_world_body.translation()),
              rtk.push_back(a.predictions[i].mean);
      if (odometry.size() < 20) return std::nullopt;
      const auto f = rigidAlign(odometry, rtk, AlignMode::Auto);
      if (!f.ok) return std::nullopt;
      return f.T_dst_src;
    };
    out.T_enu_odom[s] = fit(-1e300, 1e300);
    if (!out.T_enu_odom[s]) out.T_enu_odom[s] = a.T_root_enu.inverse();
    if (s < set.by_session.size())
      for (size_t k : set.by_session[s]) {
        const auto& kf = set.keyframes[k];
        if (auto local = fit(kf.t_s - local_window_s, kf.t_s + local_window_s))
          out.T_enu_keyframe[k] = *local * kf.T_odom_body;
      }
  });
  return out;
}

Trajectory SceneGraphResult::rigidRootPoses(const io::Session& session, int s) const {
  Trajectory out = session.poses;
  for (auto& p : out) p.T_world_body = graph.T_root_odom[size_t(s)] * p.T_world_body;
  return out;
}

Trajectory SceneGraphResult::rootPoses(const io::Session& session, int s) const {
  if (graph.T_root_keyframe.size() != keyframes.keyframes.size() ||
      size_t(s) >= keyframes.by_session.size() || keyframes.by_session[size_t(s)].empty())
    return rigidRootPoses(session, s);
  optim::Track track;
  track.odometry = &session.poses;
  std::vector<Eigen::Isometry3d> poses;
  for (size_t g : keyframes.by_session[size_t(s)]) {
    track.keyframe_scans.push_back(keyframes.keyframes[g].scan);
    track.keyframes.push_back(poses.size());
    poses.push_back(graph.T_root_keyframe[g]);
  }
  return optim::correctedScanPoses(track, poses);
}

namespace {

void recordKeyframeTimings(SceneGraphResult& r) {
  const auto& kfs = r.keyframes;
  r.timings.push_back(
      threadSummed("scene_graph/read_scans", kfs.read_s, double(kfs.points_read), "points"));
  r.timings.push_back(
      threadSummed("scene_graph/submaps", kfs.submap_s, double(kfs.points_read), "points"));
  r.timings.push_back(threadSummed("scene_graph/descriptors", kfs.descriptor_s,
                                   double(kfs.keyframes.size()), "keyframes"));
}

void adoptDetection(SceneGraphResult& r, LoopDetection detection) {
  r.loops = std::move(detection.loops);
  r.stats = detection.stats;
  r.timings.insert(r.timings.end(), detection.timings.begin(), detection.timings.end());
}

// After the loop detection: the RTK prior and its proposed loops (progress from `start`),
// RANSAC, the scenes, the root-frame refinement and the warnings.
Expected<void> completeSceneGraph(SceneGraphResult& r, const std::vector<io::Session>& sessions,
                                  const SceneGraphConfig& c,
                                  const std::vector<LoopOverride>& overrides,
                                  ProgressSink& progress, double start,
                                  const rtk::OwnFrameRtk* own_rtk) {
  if (c.graph.rtk_gate || c.proposals.enabled) {
    ProgressSink proposal_progress = progress.child(start, 1.0);
    StageClock prior_clock;
    rtk::OwnFrameRtk aligned_here;
    const bool given = own_rtk && own_rtk->computed && own_rtk->config == c.rtk_alignment &&
                       own_rtk->sessions.size() == sessions.size();
    if (!given) {
      progress.report(start, "aligning each session's RTK for the prior");
      if (const auto origin = io::defaultProjectOrigin(sessions))
        aligned_here = rtk::alignOwnFrames(sessions, *origin, c.rtk_alignment, progress);
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
    }
    auto placement = rtkPlacements(sessions, r.keyframes, c.proposals.local_window_s,
                                   given ? own_rtk->sessions : aligned_here.sessions);
    r.timings.push_back(
        prior_clock.stop("scene_graph/rtk_prior", double(sessions.size()), "sessions"));
    if (c.proposals.enabled) {
      StageClock proposal_clock;
      const auto pairs = proposalPairs(r.keyframes, r.loops, placement, c);
      auto proposed = verifyProposals(r.keyframes, placement, pairs, c.loops, proposal_progress);
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
      r.timings.push_back(
          proposal_clock.stop("scene_graph/rtk_proposals", double(pairs.size()), "candidates"));
      for (auto& l : proposed) r.loops.push_back(std::move(l));
      r.stats.rtk_proposed = proposed.size();
    }
    if (c.graph.rtk_gate) r.rtk_prior = std::move(placement);
  }
  std::vector<int> ids;
  for (const auto& s : sessions) ids.push_back(s.info.id);
  reresolveSceneGraph(r, ids, overrides, c.graph);
  std::vector<std::string> names;
  for (const auto& s : sessions) names.push_back(s.info.name);
  r.warnings = r.keyframes.warnings;
  for (auto& w : isolationWarnings(ids, names, r.graph)) r.warnings.push_back(w);
  progress.report(1.0, "scene graph built");
  return {};
}

}  // namespace

Expected<SceneGraphResult> buildSceneGraph(const std::vector<io::Session>& sessions,
                                           const SceneGraphConfig& c,
                                           const std::vector<LoopOverride>& overrides,
                                           ProgressSink& progress,
                                           const rtk::OwnFrameRtk* own_rtk) {
  SceneGraphResult r;
  auto t0 = std::chrono::steady_clock::now();
  StageClock keyframe_clock;
  ProgressSink kf_progress = progress.child(0.0, 0.7);
  auto keyframes = buildKeyframes(sessions, c.keyframes, c.btc, kf_progress);
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
  if (!keyframes) return tl::unexpected(keyframes.error());
  r.keyframes = std::move(*keyframes);
  r.keyframes_s = secondsSince(t0);
  // The submaps' voxel grids are gone (100–300 MB of free heap on the presets): back to the
  // system before the descriptor index is built.
  releaseFreeMemory();
  r.timings.push_back(
      keyframe_clock.stop("scene_graph/keyframe_pass", double(r.keyframes.scans_read), "scans"));
  recordKeyframeTimings(r);
  t0 = std::chrono::steady_clock::now();
  // Loop detection 70–95 %, then the RTK prior and its proposed loops.
  const bool with_rtk = c.graph.rtk_gate || c.proposals.enabled;
  const double detection_end = with_rtk ? 0.95 : 1.0;
  ProgressSink loop_progress = progress.child(0.7, detection_end);
  auto detection = detectLoops(r.keyframes, c.btc, c.loops, loop_progress);
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "scene graph cancelled");
  adoptDetection(r, std::move(detection));
  releaseFreeMemory();  // the index and the query batches' buffers
  r.loops_s = secondsSince(t0);
  if (auto ok = completeSceneGraph(r, sessions, c, overrides, progress, detection_end, own_rtk);
      !ok)
    return tl::unexpected(ok.error());
  return r;
}

Expected<SceneGraphResult> sceneGraphFrom(const std::vector<io::Session>& sessions,
                                          KeyframeSet keyframes, LoopDetection detection,
                                          const SceneGraphConfig& c,
                                          const std::vector<LoopOverride>& overrides,
                                          ProgressSink& progress, const rtk::OwnFrameRtk* own_rtk) {
  if (keyframes.by_session.size() != sessions.size())
    return fail(ErrorCode::InvalidArgument,
                "keyframes of " + std::to_string(keyframes.by_session.size()) + " sessions for " +
                    std::to_string(sessions.size()) + " sessions");
  for (const auto& kf : keyframes.keyframes)
    if (kf.scan >= sessions[size_t(kf.session)].poses.size())
      return fail(ErrorCode::InvalidArgument, "a keyframe names scan " + std::to_string(kf.scan) +
                                                  " of " + sessions[size_t(kf.session)].info.name +
                                                  ", which has fewer");
  SceneGraphResult r;
  r.keyframes = std::move(keyframes);
  r.keyframes_s = r.keyframes.load_s;
  recordKeyframeTimings(r);
  adoptDetection(r, std::move(detection));
  if (auto ok = completeSceneGraph(r, sessions, c, overrides, progress, 0.0, own_rtk); !ok)
    return tl::unexpected(ok.error());
  return r;
}

void reresolveSceneGraph(SceneGraphResult& r, const std::vector<int>& ids,
                         const std::vector<LoopOverride>& overrides, const SessionGraphConfig& c) {
  std::erase_if(r.timings, [](const StageTiming& t) {
    return t.name == "scene_graph/session_graph" || t.name == "scene_graph/root_frame";
  });
  StageClock graph_clock;
  r.graph = buildSessionGraph(r.keyframes, r.loops, ids, overrides, c, r.rtk_prior);
  r.timings.push_back(
      graph_clock.stop("scene_graph/session_graph", double(r.loops.size()), "loops"));
  r.root_frame = {};
  StageClock root_clock;
  if (c.refine_root_frame)
    r.graph.T_root_keyframe = refineRootFrame(r.keyframes, r.loops, r.graph, c.refine_iterations,
                                              c.refine_gate_m, &r.root_frame);
  r.timings.push_back(
      root_clock.stop("scene_graph/root_frame", double(r.keyframes.keyframes.size()), "keyframes"));
}

}  // namespace umf::graph
