#include "graph/session_graph.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

#include "common/rigid_align.h"

namespace umf::graph {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
const char* kUserRejected = "rejected by the user";

// The transform odometry frame b -> odometry frame a that one loop implies.
Eigen::Isometry3d impliedTransform(const KeyframeSet& set, const Loop& l) {
  const Keyframe& a = set.keyframes[l.kf_a];
  const Keyframe& b = set.keyframes[l.kf_b];
  return a.T_odom_body * l.T_a_b * b.T_odom_body.inverse();
}

void applyOverrides(std::vector<Loop>& loops, const std::vector<LoopOverride>& overrides) {
  for (auto& loop : loops)
    for (const auto& o : overrides) {
      const bool same = o.session_a == loop.session_a && o.session_b == loop.session_b &&
                        std::abs(o.time_a - loop.time_a) < 1e-3 &&
                        std::abs(o.time_b - loop.time_b) < 1e-3;
      if (!same) continue;
      loop.accepted = o.accept;
      loop.reason = o.accept ? "" : kUserRejected;
      loop.forced = o.accept;  // user-accepted loops bypass RANSAC
    }
}

// Drift lets loops far apart along the flights disagree by metres, so the pair-wide RANSAC
// tolerance is loose; loops close together must agree closely. An inlier whose median
// disagreement with its neighbours (within local_window_m of path on both sessions) exceeds
// local_tolerance_m plus the drift rate over the gap leaves the inliers, with the reason kept.
void dropLocallyInconsistent(const KeyframeSet& set, std::vector<Loop*>& inliers,
                             const SessionGraphConfig& c, size_t min_neighbours = 2,
                             bool drop_isolated = false) {
  auto path_gap = [&](const Loop& x, const Loop& y) {
    return std::abs(set.keyframes[x.kf_a].path_m - set.keyframes[y.kf_a].path_m) +
           std::abs(set.keyframes[x.kf_b].path_m - set.keyframes[y.kf_b].path_m);
  };
  std::vector<Loop*> kept;
  for (Loop* l : inliers) {
    if (l->rtk_confirmed) {  // RTK fixed at both keyframes agrees: no neighbour needed
      kept.push_back(l);
      continue;
    }
    const Eigen::Vector3d p_b = set.keyframes[l->kf_b].T_odom_body.translation();
    const Eigen::Vector3d placed = impliedTransform(set, *l) * p_b;
    std::vector<double> excess;  // disagreement beyond the tolerance, per neighbour
    for (Loop* n : inliers) {
      const double gap = path_gap(*l, *n);
      if (n == l || gap > c.local_window_m) continue;
      const double disagreement = (impliedTransform(set, *n) * p_b - placed).norm();
      excess.push_back(disagreement - c.local_tolerance_m - c.ransac_tolerance_rate * gap);
    }
    if (excess.size() >= min_neighbours && !excess.empty()) {
      std::nth_element(excess.begin(), excess.begin() + long(excess.size() / 2), excess.end());
      const double median = excess[excess.size() / 2];
      if (median > 0.0) {
        l->local_disagreement_m = median + c.local_tolerance_m;
        continue;
      }
    } else if (drop_isolated && excess.empty()) {
      l->local_disagreement_m = -1.0;  // no neighbour to confirm it
      continue;
    }
    kept.push_back(l);
  }
  inliers = std::move(kept);
}

// Least-squares pair transform from loops: where each puts keyframe b (and two points 20 m
// beside it, for the rotation) in frame a against where b is in frame b.
std::optional<Eigen::Isometry3d> fitPairTransform(const KeyframeSet& set,
                                                  const std::vector<Loop*>& loops) {
  if (loops.size() < 2) return std::nullopt;
  std::vector<Eigen::Vector3d> src, dst;
  for (Loop* l : loops) {
    const Keyframe& ka = set.keyframes[l->kf_a];
    const Keyframe& kb = set.keyframes[l->kf_b];
    for (const Eigen::Vector3d& offset :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), Eigen::Vector3d(0, 20, 0)}) {
      src.push_back(kb.T_odom_body.translation() + offset);
      dst.push_back(ka.T_odom_body * l->T_a_b *
                    (kb.T_odom_body.inverse() * (kb.T_odom_body.translation() + offset)));
    }
  }
  const auto fit = rigidAlign(src, dst, AlignMode::Full);
  if (!fit.ok) return std::nullopt;
  return fit.T_dst_src;
}

// RANSAC over one session pair's loops: every loop's implied transform is a hypothesis; the
// one that places the most loops' keyframes within tolerance wins.
SessionEdge ransacPair(const KeyframeSet& set, std::vector<Loop*>& pair_loops, int a, int b,
                       const SessionGraphConfig& c) {
  SessionEdge edge;
  edge.a = a, edge.b = b;
  std::vector<Loop*> candidates;
  for (Loop* l : pair_loops)
    if (l->accepted) candidates.push_back(l);
  auto residual = [&](const Eigen::Isometry3d& T, const Loop& l, double& rotation_deg) {
    const Eigen::Isometry3d implied = impliedTransform(set, l);
    const Eigen::Vector3d p_b = set.keyframes[l.kf_b].T_odom_body.translation();
    rotation_deg = Eigen::AngleAxisd(T.linear().transpose() * implied.linear()).angle() / kDegToRad;
    return (T * p_b - implied * p_b).norm();
  };
  auto tolerance = [&](const Loop& l) {
    return c.ransac_tolerance_m +
           c.ransac_tolerance_rate * (set.keyframes[l.kf_a].path_m + set.keyframes[l.kf_b].path_m);
  };
  std::vector<Loop*> best_inliers;
  Eigen::Isometry3d best = Eigen::Isometry3d::Identity();
  double best_cost = 1e300;
  auto inliersOf = [&](const Eigen::Isometry3d& T, double& cost) {
    std::vector<Loop*> inliers;
    cost = 0.0;
    for (Loop* l : candidates) {
      double rot = 0.0;
      const double r = residual(T, *l, rot);
      if (r < tolerance(*l) && rot < c.ransac_rotation_deg) inliers.push_back(l), cost += r;
    }
    return inliers;
  };
  for (Loop* h : candidates) {
    Eigen::Isometry3d T = impliedTransform(set, *h);
    double cost = 0.0;
    auto inliers = inliersOf(T, cost);
    // One local-optimisation step (LO-RANSAC): a single loop's degree of rotation error,
    // carried a kilometre along the flights, misplaces far loops by more than the tolerance.
    if (auto refit = fitPairTransform(set, inliers)) {
      double refit_cost = 0.0;
      auto more = inliersOf(*refit, refit_cost);
      if (more.size() > inliers.size()) inliers = std::move(more), T = *refit, cost = refit_cost;
    }
    if (inliers.size() > best_inliers.size() ||
        (inliers.size() == best_inliers.size() && cost < best_cost))
      best_inliers = inliers, best = T, best_cost = cost;
  }
  dropLocallyInconsistent(set, best_inliers, c);
  if (auto refit = fitPairTransform(set, best_inliers)) {
    best = *refit;
    // The inliers again against the refined transform: a hypothesis that is itself a degree
    // or two off lets a loop turned by 6° pass (farmland, bench-loops seed 5).
    std::erase_if(best_inliers, [&](Loop* l) {
      double rot = 0.0;
      const double r = residual(best, *l, rot);
      return r >= tolerance(*l) || rot >= c.ransac_rotation_deg;
    });
  }
  const bool enough = int(best_inliers.size()) >= c.min_pair_loops;
  for (Loop* l : candidates) {
    double rot = 0.0;
    l->ransac_residual_m = residual(best, *l, rot);
    const bool inlier =
        std::find(best_inliers.begin(), best_inliers.end(), l) != best_inliers.end();
    if (l->forced) continue;
    if (!inlier && l->local_disagreement_m > 0.0) {
      l->accepted = false;
      l->reason = "RANSAC: " + std::to_string(l->local_disagreement_m).substr(0, 4) +
                  " m from the loops next to it";
    } else if (!inlier) {
      l->accepted = false;
      l->reason = "RANSAC: " + std::to_string(l->ransac_residual_m).substr(0, 5) +
                  " m from the session-pair transform";
    } else if (!enough) {
      l->accepted = false;
      l->reason = "RANSAC: only " + std::to_string(best_inliers.size()) +
                  " consistent loop(s) for this session pair";
    }
  }
  for (Loop* l : pair_loops) (l->accepted ? edge.loops_accepted : edge.loops_rejected)++;
  edge.connected = edge.loops_accepted > 0;
  edge.T_a_b = best;
  return edge;
}

// Intra-session loops have no session-pair transform to agree with, only the odometry check
// at verification; loops close together along the flight must still agree on the drift
// correction. Repetitive structure (factory bays) gives ICP minima a bay off that the
// odometry tolerance, which grows with the path between the keyframes, lets through.
void rejectLocallyInconsistentIntra(const KeyframeSet& set, std::vector<Loop>& loops,
                                    const SessionGraphConfig& c) {
  std::map<int, std::vector<Loop*>> by_session;
  for (auto& l : loops)
    if (l.kind == LoopKind::Intra && l.accepted && !l.forced) by_session[l.session_a].push_back(&l);
  for (auto& [session, list] : by_session) {
    std::vector<Loop*> kept = list;
    dropLocallyInconsistent(set, kept, c, 1, c.intra_need_neighbour);
    for (Loop* l : list) {
      if (std::find(kept.begin(), kept.end(), l) != kept.end()) continue;
      l->accepted = false;
      l->reason = l->local_disagreement_m < 0.0
                      ? "local check: no intra-session loop next to it confirms it"
                      : "local check: " + std::to_string(l->local_disagreement_m).substr(0, 4) +
                            " m from the intra-session loops next to it";
      l->local_disagreement_m = std::max(0.0, l->local_disagreement_m);
    }
  }
}

// Inter loops against the sessions' RTK-only placements, before RANSAC sees them.
void rejectAgainstRtk(const KeyframeSet& set, std::vector<Loop>& loops, const RtkPrior& rtk,
                      const SessionGraphConfig& c) {
  for (auto& l : loops) {
    const RtkCheck check = checkAgainstRtk(set, l, rtk, c);
    l.rtk_disagreement_m = check.disagreement_m, l.rtk_confirmed = check.confirmed;
    if (l.accepted && !l.forced && check.rejects()) {
      l.accepted = false;
      l.reason = "disagrees with the sessions' RTK placement by " +
                 std::to_string(l.rtk_disagreement_m).substr(0, 5) + " m";
    }
  }
}

}  // namespace

RtkCheck checkAgainstRtk(const KeyframeSet& set, const Loop& l, const RtkPrior& rtk,
                         const SessionGraphConfig& c) {
  RtkCheck out;
  if (l.kind != LoopKind::Inter || !rtk.gatesWith(l.session_a) || !rtk.gatesWith(l.session_b))
    return out;
  auto get = [](const std::vector<std::optional<Eigen::Isometry3d>>& list,
                size_t i) -> const Eigen::Isometry3d* {
    return i < list.size() && list[i] ? &*list[i] : nullptr;
  };
  const Keyframe& b = set.keyframes[l.kf_b];
  const auto* kf_a = get(rtk.T_enu_keyframe, l.kf_a);
  const auto* kf_b = get(rtk.T_enu_keyframe, l.kf_b);
  const auto* enu_a = get(rtk.T_enu_odom, size_t(l.session_a));
  const auto* enu_b = get(rtk.T_enu_odom, size_t(l.session_b));
  if (kf_a && kf_b) {
    const Eigen::Vector3d rtk_t = (kf_a->inverse() * *kf_b).translation();
    out.disagreement_m = (l.T_a_b.translation() - rtk_t).norm();
    out.tolerance_m = c.rtk_gate_local_m;
  } else if (enu_a && enu_b) {
    const Eigen::Vector3d p_b = b.T_odom_body.translation();
    const Eigen::Vector3d via_loop = *enu_a * (impliedTransform(set, l) * p_b);
    out.disagreement_m = (via_loop - *enu_b * p_b).norm();
    out.tolerance_m = c.rtk_gate_m + c.rtk_gate_rate * (set.keyframes[l.kf_a].path_m + b.path_m);
  } else {
    return out;
  }
  out.confirmed = kf_a && kf_b && out.disagreement_m <= out.tolerance_m;
  return out;
}

SessionGraph buildSessionGraph(const KeyframeSet& set, std::vector<Loop>& loops,
                               const std::vector<int>& session_ids,
                               const std::vector<LoopOverride>& overrides,
                               const SessionGraphConfig& c, const RtkPrior& rtk) {
  SessionGraph g;
  const int n = int(session_ids.size());
  // RANSAC verdicts are recomputed from the ICP verdicts; a manual loop that ICP verified is
  // the user's word and bypasses RANSAC (one that ICP refused stays rejected, with the reason).
  for (auto& l : loops) {
    l.accepted = l.verified;
    l.reason = l.accepted ? "" : l.verification_reason;
    l.forced = l.manual && l.verified;
    l.local_disagreement_m = 0.0;
  }
  applyOverrides(loops, overrides);
  if (c.rtk_gate) rejectAgainstRtk(set, loops, rtk, c);
  std::map<std::pair<int, int>, std::vector<Loop*>> by_pair;
  for (auto& l : loops)
    if (l.kind == LoopKind::Inter)
      by_pair[{std::min(l.session_a, l.session_b), std::max(l.session_a, l.session_b)}].push_back(
          &l);
  for (auto& [pair, list] : by_pair) {
    // Orient every loop of the pair a -> b with a the smaller index for the hypotheses.
    for (Loop* l : list)
      if (l->session_a != pair.first) {
        std::swap(l->kf_a, l->kf_b), std::swap(l->session_a, l->session_b);
        std::swap(l->time_a, l->time_b);
        const Eigen::Isometry3d T = l->T_a_b;
        l->T_a_b = T.inverse();
        // (T exp(η))⁻¹ = T⁻¹ exp(−Ad(T) η): the inverse's information is Ad(T⁻¹)ᵀ I Ad(T⁻¹).
        const place::Matrix6d A = place::adjoint(T.inverse());
        l->information = A.transpose() * l->information * A;
      }
    g.edges.push_back(ransacPair(set, list, pair.first, pair.second, c));
  }
  rejectLocallyInconsistentIntra(set, loops, c);

  // Scenes: BFS over connected edges, started from the smallest unvisited session id.
  std::vector<int> order(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) order[size_t(i)] = i;
  std::sort(order.begin(), order.end(),
            [&](int x, int y) { return session_ids[size_t(x)] < session_ids[size_t(y)]; });
  g.scene_of_session.assign(size_t(n), -1);
  g.T_root_odom.assign(size_t(n), Eigen::Isometry3d::Identity());
  for (int start : order) {
    if (g.scene_of_session[size_t(start)] >= 0) continue;
    Scene scene;
    scene.id = int(g.scenes.size()), scene.root = start;
    std::deque<std::pair<int, int>> queue{{start, -1}};
    g.scene_of_session[size_t(start)] = scene.id;
    while (!queue.empty()) {
      const auto [s, parent] = queue.front();
      queue.pop_front();
      scene.sessions.push_back(s), scene.parent.push_back(parent);
      // Neighbours in session-id order, so the tree does not depend on the edge order.
      std::vector<std::pair<int, Eigen::Isometry3d>> next;
      for (const auto& e : g.edges) {
        if (!e.connected) continue;
        if (e.a == s && g.scene_of_session[size_t(e.b)] < 0) next.push_back({e.b, e.T_a_b});
        if (e.b == s && g.scene_of_session[size_t(e.a)] < 0)
          next.push_back({e.a, e.T_a_b.inverse()});
      }
      std::sort(next.begin(), next.end(), [&](auto& x, auto& y) {
        return session_ids[size_t(x.first)] < session_ids[size_t(y.first)];
      });
      for (const auto& [t, T_s_t] : next) {
        if (g.scene_of_session[size_t(t)] >= 0) continue;
        g.scene_of_session[size_t(t)] = scene.id;
        g.T_root_odom[size_t(t)] = g.T_root_odom[size_t(s)] * T_s_t;
        queue.push_back({t, s});
      }
    }
    g.scenes.push_back(std::move(scene));
  }
  return g;
}

}  // namespace umf::graph
