#include "graph/loops.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>

namespace umf::graph {
namespace {

using Clock = std::chrono::steady_clock;

struct Verified {
  size_t kf_a, kf_b, query;
  int votes;
  place::BtcMatch match;
};

place::BtcMatch invertedMatch(place::BtcMatch match) {
  match.T_db_query = match.T_db_query.inverse();
  return match;
}

// Of two finds of one keyframe pair, the one kept: the larger plane overlap, on a tie the
// one found by the older keyframe's query (the first in query order).
bool preferred(double overlap, size_t query, double other_overlap, size_t other_query) {
  return overlap != other_overlap ? overlap > other_overlap : query < other_query;
}

// One entry per keyframe pair when both keyframes found each other.
std::vector<Verified> uniquePairs(const std::vector<std::vector<Verified>>& per_query) {
  std::map<std::pair<size_t, size_t>, Verified> by_pair;
  for (const auto& list : per_query)
    for (const auto& v : list) {
      const auto [it, inserted] = by_pair.try_emplace({v.kf_a, v.kf_b}, v);
      if (!inserted && preferred(v.match.plane_overlap, v.query, it->second.match.plane_overlap,
                                 it->second.query))
        it->second = v;
    }
  std::vector<Verified> out;
  for (auto& [pair, v] : by_pair) out.push_back(v);
  return out;
}

// Fills the ICP part of a loop from the submap-frame guess T_sa_sb.
void runIcp(const KeyframeSet& set, const place::IcpTarget& target, Loop& loop,
            const Eigen::Isometry3d& T_sa_sb_guess, const LoopConfig& c) {
  const Keyframe& a = set.keyframes[loop.kf_a];
  const Keyframe& b = set.keyframes[loop.kf_b];
  const auto icp = place::icpPointToPlane(b.cloud, target, T_sa_sb_guess, c.icp);
  loop.icp_fitness = icp.fitness, loop.icp_rmse_m = icp.rmse_m;
  loop.icp_roughness_m = icp.target_roughness_m;
  loop.T_a_b = bodyTransform(a, b, icp.T_target_source);
  loop.T_a_b_guess = bodyTransform(a, b, T_sa_sb_guess);
  // T_a_b = (T_bodyA_submapA) · T_sa_sb · (T_submapB_bodyB).
  loop.information =
      place::informationOfProduct(icp.information, b.T_odom_submap.inverse() * b.T_odom_body);
  const bool sparse_but_consistent = icp.fitness >= c.sparse_min_fitness &&
                                     icp.rmse_m <= c.icp.max_rmse_m &&
                                     loop.plane_overlap >= c.sparse_min_plane_overlap;
  const bool proposed_and_refined =
      loop.rtk_proposed && icp.fitness >= c.proposal_min_fitness && icp.rmse_m <= c.icp.max_rmse_m;
  loop.accepted = icp.accepted || sparse_but_consistent || proposed_and_refined;
  if (!icp.accepted)
    loop.reason = "ICP: fitness " + std::to_string(icp.fitness).substr(0, 4) + ", RMSE " +
                  std::to_string(icp.rmse_m).substr(0, 5) + " m";
  // The vertical of frame b, carried into frame a by the transform the loop implies.
  const Eigen::Matrix3d R_odom =
      a.T_odom_body.linear() * loop.T_a_b.linear() * b.T_odom_body.linear().transpose();
  loop.tilt_deg = std::acos(std::clamp(R_odom(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
  if (loop.accepted && loop.tilt_deg > c.max_tilt_deg) {
    loop.accepted = false;
    loop.reason = "tilts the odometry frames by " + std::to_string(loop.tilt_deg).substr(0, 4) +
                  "° (the odometry is level)";
  }
  if (loop.accepted && loop.kind == LoopKind::Intra) {
    // The loop and odometry must agree on how far apart the keyframes are, up to drift.
    const Eigen::Isometry3d odom = a.T_odom_body.inverse() * b.T_odom_body;
    loop.odometry_disagreement_m = (odom.translation() - loop.T_a_b.translation()).norm();
    const double tolerance =
        c.intra_tolerance_m + c.intra_tolerance_rate * std::abs(b.path_m - a.path_m);
    if (loop.odometry_disagreement_m > tolerance) {
      loop.accepted = false;
      loop.reason = "disagrees with odometry by " +
                    std::to_string(loop.odometry_disagreement_m).substr(0, 5) + " m";
    }
  }
  loop.verified = loop.accepted;
  loop.verification_reason = loop.reason;
}

Loop makeLoop(const KeyframeSet& set, size_t kf_a, size_t kf_b) {
  Loop loop;
  loop.kf_a = kf_a, loop.kf_b = kf_b;
  const Keyframe& a = set.keyframes[kf_a];
  const Keyframe& b = set.keyframes[kf_b];
  loop.session_a = a.session, loop.session_b = b.session;
  loop.time_a = a.t_s, loop.time_b = b.t_s;
  loop.kind = a.session == b.session ? LoopKind::Intra : LoopKind::Inter;
  return loop;
}

// Loops in keyframe-pair order, and the counts of what reached and what passed ICP.
void sortAndCount(LoopDetection& d) {
  std::sort(d.loops.begin(), d.loops.end(), [](const Loop& x, const Loop& y) {
    return x.kf_a != y.kf_a ? x.kf_a < y.kf_a : x.kf_b < y.kf_b;
  });
  d.stats.descriptor_verified = d.loops.size();
  d.stats.icp_verified = size_t(
      std::count_if(d.loops.begin(), d.loops.end(), [](const Loop& l) { return l.accepted; }));
}

// Adds each timing of `more` to the entry of the same name in `timings` (appended if new).
void addTimings(StageTimings& timings, const StageTimings& more) {
  for (const auto& t : more) {
    auto it = std::find_if(timings.begin(), timings.end(),
                           [&](const StageTiming& x) { return x.name == t.name; });
    if (it == timings.end()) {
      timings.push_back(t);
      continue;
    }
    it->wall_s += t.wall_s, it->cpu_s += t.cpu_s, it->items += t.items;
  }
}

}  // namespace

LoopDetection detectLoops(const KeyframeSet& set, const place::BtcConfig& btc, const LoopConfig& c,
                          ProgressSink& progress, QuerySlice slice) {
  LoopDetection out;
  StageClock database_clock;
  place::BtcDatabase db(btc);
  size_t triangles = 0;
  for (const auto& kf : set.keyframes)
    db.addShared(kf.descriptor), triangles += kf.descriptor.triangles.size();  // set outlives db
  db.prepare();
  out.timings.push_back(
      database_clock.stop("scene_graph/descriptor_database", double(triangles), "triangles"));
  const size_t n = set.keyframes.size();
  const size_t parts = size_t(std::max(1, slice.parts)), first = size_t(std::max(0, slice.index));
  std::vector<size_t> queries;
  for (size_t q = first; q < n; q += parts) queries.push_back(q);
  StageClock retrieval_clock;

  // Retrieval and descriptor verification, every keyframe against all the others except its
  // own session's neighbours in time; a pair found from both ends is kept once, below. The
  // queries go to the database in batches (its searches share the cache across a batch).
  std::vector<std::vector<Verified>> verified(n);
  double retrieval_s = 0.0;
  std::atomic<long> verify_ns{0};
  std::atomic<size_t> candidates{0};
  std::mutex report_mutex;
  constexpr size_t kBatch = 256;
  for (size_t begin = 0; begin < queries.size() && !progress.cancelled(); begin += kBatch) {
    const size_t end = std::min(queries.size(), begin + kBatch);
    std::vector<const place::BtcDescriptor*> batch;
    std::vector<std::vector<uint8_t>> accepted;
    for (size_t i = begin; i < end; ++i) {
      const size_t q = queries[i];
      const Keyframe& query = set.keyframes[q];
      batch.push_back(&query.descriptor);
      auto& table = accepted.emplace_back(n, 0);
      for (size_t f = 0; f < n; ++f) {
        const Keyframe& other = set.keyframes[f];
        table[f] = f != q && (other.session != query.session ||
                              std::abs(other.t_s - query.t_s) >= c.intra_min_separation_s);
      }
    }
    double batch_s = 0.0;
    const auto found =
        db.queryBatch(batch, accepted, &batch_s, [&] { return progress.cancelled(); });
    retrieval_s += batch_s;
    if (progress.cancelled()) break;  // the batch's candidates are incomplete
    oneapi::tbb::parallel_for(begin, end, [&](size_t i) {
      if (progress.cancelled()) return;
      const size_t q = queries[i];
      const Keyframe& query = set.keyframes[q];
      const auto t1 = Clock::now();
      candidates += found[i - begin].size();
      for (const auto& cand : found[i - begin]) {
        auto match = db.verify(query.descriptor, cand);
        if (!match.ok) continue;
        if (cand.frame < q)
          verified[q].push_back({cand.frame, q, q, cand.votes, match});
        else  // the loop runs from the older keyframe: invert the descriptor's transform
          verified[q].push_back({q, cand.frame, q, cand.votes, invertedMatch(match)});
      }
      std::sort(verified[q].begin(), verified[q].end(), [](const Verified& x, const Verified& y) {
        return x.match.plane_overlap > y.match.plane_overlap;
      });
      if (int(verified[q].size()) > c.loops_per_query)
        verified[q].resize(size_t(c.loops_per_query));
      verify_ns += long(std::chrono::nanoseconds(Clock::now() - t1).count());
    });
    progress.report(0.6 * double(end) / double(queries.size()), "place recognition");
  }
  const size_t nq = queries.size();
  out.timings.push_back(
      retrieval_clock.stop("scene_graph/place_recognition", double(nq), "queries"));
  out.timings.push_back(threadSummed("scene_graph/retrieval", retrieval_s, double(nq), "queries"));
  out.timings.push_back(threadSummed("scene_graph/descriptor_verification",
                                     1e-9 * double(verify_ns.load()), double(candidates.load()),
                                     "candidates"));
  out.stats.queries = nq;
  out.stats.candidates = candidates.load();
  out.stats.retrieval_ms_per_query = nq ? 1e3 * retrieval_s / double(nq) : 0.0;
  out.stats.verification_ms_per_candidate =
      candidates.load() ? 1e-6 * double(verify_ns.load()) / double(candidates.load()) : 0.0;

  // ICP, grouped by target keyframe so that each target's k-d tree and normals are built once.
  StageClock icp_clock;
  std::map<size_t, std::vector<Verified>> by_target;
  for (auto& v : uniquePairs(verified)) by_target[v.kf_a].push_back(v);
  std::vector<std::pair<size_t, std::vector<Verified>>> groups(by_target.begin(), by_target.end());
  std::vector<std::vector<Loop>> group_loops(groups.size());
  std::atomic<long> icp_ns{0};
  std::atomic<size_t> groups_done{0};
  oneapi::tbb::parallel_for(size_t(0), groups.size(), [&](size_t g) {
    if (progress.cancelled()) return;
    const auto t0 = Clock::now();
    const place::IcpTarget target(set.keyframes[groups[g].first].cloud, c.icp);
    for (const auto& v : groups[g].second) {
      if (progress.cancelled()) return;  // a group may hold dozens of candidates
      Loop loop = makeLoop(set, v.kf_a, v.kf_b);
      loop.query_kf = v.query;
      loop.votes = v.votes, loop.consistent_pairs = v.match.consistent_pairs;
      loop.plane_overlap = v.match.plane_overlap;
      runIcp(set, target, loop, v.match.T_db_query, c);
      group_loops[g].push_back(std::move(loop));
    }
    icp_ns += long(std::chrono::nanoseconds(Clock::now() - t0).count());
    const size_t d = ++groups_done;
    std::lock_guard lock(report_mutex);
    progress.report(0.6 + 0.4 * double(d) / double(groups.size()), "ICP verification");
  });
  for (auto& list : group_loops)
    for (auto& loop : list) out.loops.push_back(std::move(loop));
  out.timings.push_back(
      icp_clock.stop("scene_graph/icp_verification", double(out.loops.size()), "candidates"));
  sortAndCount(out);
  out.stats.icp_ms_per_loop =
      out.loops.empty() ? 0.0 : 1e-6 * double(icp_ns.load()) / double(out.loops.size());
  return out;
}

LoopDetection mergeLoopSlices(std::vector<LoopDetection> slices) {
  LoopDetection out;
  std::map<std::pair<size_t, size_t>, Loop> by_pair;
  double retrieval_ms = 0.0, verification_ms = 0.0, icp_ms = 0.0;
  size_t loops_verified = 0;
  for (auto& slice : slices) {
    const auto& s = slice.stats;
    out.stats.queries += s.queries, out.stats.candidates += s.candidates;
    retrieval_ms += s.retrieval_ms_per_query * double(s.queries);
    verification_ms += s.verification_ms_per_candidate * double(s.candidates);
    icp_ms += s.icp_ms_per_loop * double(slice.loops.size());
    loops_verified += slice.loops.size();
    addTimings(out.timings, slice.timings);
    for (auto& loop : slice.loops) {
      const auto [it, inserted] = by_pair.try_emplace({loop.kf_a, loop.kf_b}, loop);
      if (!inserted && preferred(loop.plane_overlap, loop.query_kf, it->second.plane_overlap,
                                 it->second.query_kf))
        it->second = std::move(loop);
    }
  }
  for (auto& [pair, loop] : by_pair) out.loops.push_back(std::move(loop));
  sortAndCount(out);
  const auto per = [](double total, size_t n) { return n ? total / double(n) : 0.0; };
  out.stats.retrieval_ms_per_query = per(retrieval_ms, out.stats.queries);
  out.stats.verification_ms_per_candidate = per(verification_ms, out.stats.candidates);
  out.stats.icp_ms_per_loop = per(icp_ms, loops_verified);
  return out;
}

Loop verifyLoop(const KeyframeSet& set, size_t kf_a, size_t kf_b,
                const Eigen::Isometry3d& guess_T_a_b, const LoopConfig& c, bool rtk_proposed,
                double plane_overlap) {
  Loop loop = makeLoop(set, kf_a, kf_b);
  loop.rtk_proposed = rtk_proposed, loop.plane_overlap = plane_overlap;
  const Keyframe& a = set.keyframes[kf_a];
  const Keyframe& b = set.keyframes[kf_b];
  // T_sa_sb = T_submapA_bodyA · T_a_b · T_bodyB_submapB.
  const Eigen::Isometry3d guess = a.T_odom_submap.inverse() * a.T_odom_body * guess_T_a_b *
                                  b.T_odom_body.inverse() * b.T_odom_submap;
  const place::IcpTarget target(a.cloud, c.icp);
  runIcp(set, target, loop, guess, c);
  return loop;
}

}  // namespace umf::graph
