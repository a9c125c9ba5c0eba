#include "pipeline/loop_bench.h"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

#include "eval/baselines.h"
#include "eval/ground_truth.h"
#include "eval/loop_eval.h"
#include "pipeline/report_parts.h"

namespace umf::pipeline {
namespace {

// sqrt(trace) of the translation block of information⁻¹: the loop's own 3-D position σ.
double translationSigma(const place::Matrix6d& information) {
  const Eigen::FullPivLU<place::Matrix6d> lu(information);
  if (!lu.isInvertible()) return INFINITY;
  return std::sqrt(lu.inverse().topLeftCorner<3, 3>().trace());
}

// The least-squares slope of y over x from element `from` on (0 with fewer than two points).
double leastSquaresSlope(const std::vector<double>& x, const std::vector<double>& y,
                         size_t from = 0) {
  const size_t m = x.size() > from ? x.size() - from : 0;
  if (m < 2) return 0.0;
  const double mx = std::accumulate(x.begin() + long(from), x.end(), 0.0) / double(m);
  const double my = std::accumulate(y.begin() + long(from), y.end(), 0.0) / double(m);
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = from; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

// Retrieval time per query against databases of growing size: random subsets (fixed seed)
// of the preset's keyframes, the same query keyframes each time. The slope of log(time)
// over log(size) is 1 for linear growth and tends to 0 for logarithmic growth.
nlohmann::json retrievalGrowth(const graph::KeyframeSet& set) {
  const size_t n = set.keyframes.size();
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::mt19937 rng(7);
  std::shuffle(order.begin(), order.end(), rng);
  const size_t queries = std::min<size_t>(40, n);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> log_size, log_ms;
  std::vector<size_t> sizes;  // n/16, n/8, n/4, n/2, n, none below 16 frames
  for (size_t divisor : {16, 8, 4, 2, 1})
    if (n / divisor >= 16 || divisor == 1) sizes.push_back(n / divisor);
  for (const size_t size : sizes) {
    place::BtcDatabase db;
    for (size_t k = 0; k < size; ++k) db.addShared(set.keyframes[order[k]].descriptor);
    db.query(set.keyframes[order[0]].descriptor, [](size_t) { return true; });  // builds the index
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t q = 0; q < queries; ++q)
      db.query(set.keyframes[order[n - 1 - q]].descriptor, [](size_t) { return true; });
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        double(queries);
    rows.push_back({{"database_frames", size}, {"ms_per_query", ms}});
    log_size.push_back(std::log(double(size))), log_ms.push_back(std::log(std::max(ms, 1e-6)));
  }
  return {{"points", rows}, {"log_log_slope", leastSquaresSlope(log_size, log_ms)}};
}

}  // namespace

nlohmann::json judgeSceneGraph(const std::vector<io::Session>& session_list,
                               const graph::SceneGraphConfig& config, ProgressSink& progress) {
  nlohmann::json row = nlohmann::json::object();
  std::vector<Trajectory> truth;
  std::optional<io::Geodetic> truth_origin;
  for (const auto& s : session_list) {
    auto gt = eval::readGroundTruth(s.folder);
    if (!gt) return row["error"] = gt.error().describe(), row;
    truth_origin = gt->enu_origin;
    truth.push_back(gt->poses);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto r = graph::buildSceneGraph(session_list, config, {}, progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r) return row["error"] = r.error().describe(), row;
  const auto lt = eval::evaluateLoops(r->keyframes, r->loops, truth);
  const auto icp = eval::scoreLoops(r->loops, lt, [](const graph::Loop& l) { return l.verified; });
  const auto kept = eval::scoreLoops(r->loops, lt, [](const graph::Loop& l) { return l.accepted; });

  // Mutual offsets: RTK-only georeference (each session alone) versus the root frame, both
  // compared in the truth's ENU frame after one rigid alignment of the root session.
  const io::EnuFrame truth_frame(*truth_origin);
  const std::vector<Trajectory> rtk_only = eval::rtkOnlyPoses(session_list, truth_frame);
  std::vector<Trajectory> root, rigid;
  for (size_t s = 0; s < session_list.size(); ++s) {
    const auto& session = session_list[s];
    root.push_back(r->rootPoses(session, int(s)));
    rigid.push_back(r->rigidRootPoses(session, int(s)));
  }
  std::vector<Trajectory> raw;
  for (const auto& session : session_list) raw.push_back(session.poses);
  const size_t root_session = size_t(r->graph.scenes.front().root);
  const double ate_raw = eval::interSessionAte(raw, truth, root_session);
  const double ate_rtk = eval::interSessionAte(rtk_only, truth, root_session);
  const double ate_root = eval::interSessionAte(root, truth, root_session);
  const double offset_raw =
      eval::offsetWhereSessionsMeet(raw, truth, root_session, r->keyframes, r->loops, lt);
  const double offset_root =
      eval::offsetWhereSessionsMeet(root, truth, root_session, r->keyframes, r->loops, lt);
  const double ate_rigid = eval::interSessionAte(rigid, truth, root_session);
  const double offset_rigid =
      eval::offsetWhereSessionsMeet(rigid, truth, root_session, r->keyframes, r->loops, lt);
  size_t pairs_connected = 0;
  for (const auto& [a, b] : lt.overlapping_session_pairs)
    pairs_connected += r->graph.scene_of_session[size_t(a)] == r->graph.scene_of_session[size_t(b)];

  std::vector<size_t> keypoints, triangles, cloud;
  for (const auto& kf : r->keyframes.keyframes)
    keypoints.push_back(kf.descriptor.keypoints.size()),
        triangles.push_back(kf.descriptor.triangles.size()), cloud.push_back(kf.cloud.size());
  auto median = [](std::vector<size_t> v) {
    if (v.empty()) return size_t(0);
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  // Every loop that reached ICP with its scores and its error against the truth, so that a
  // precision below 1 can be looked into and the gates tuned on evidence.
  nlohmann::json loops = nlohmann::json::array();
  for (size_t i = 0; i < r->loops.size(); ++i) {
    const auto& l = r->loops[i];
    auto loop = loopScoresJson(l);
    loop["kf_a"] = l.kf_a, loop["kf_b"] = l.kf_b;
    loop["true"] = bool(lt.loop_true[i]);
    loop["translation_error_m"] = lt.translation_error_m[i];
    loop["rotation_error_deg"] = lt.rotation_error_deg[i];
    loop["chi2_icp"] = lt.error_twist[i].dot(l.information * lt.error_twist[i]);
    loop["sigma_t_icp_m"] = translationSigma(l.information);
    loops.push_back(std::move(loop));
  }
  row["loops"] = loops;
  row["retrieval_growth"] = retrievalGrowth(r->keyframes);
  row["keypoints_median"] = median(keypoints);
  row["triangles_median"] = median(triangles);
  row["submap_points_median"] = median(cloud);
  row["keyframes"] = r->keyframes.keyframes.size();
  row["candidates"] = r->stats.candidates;
  row["rtk_proposed"] = r->stats.rtk_proposed;
  row["descriptor_verified"] = r->stats.descriptor_verified;
  row["icp_verified"] = icp.total;
  row["kept_after_ransac"] = kept.total;
  row["precision_icp"] = icp.precision();
  row["precision_ransac"] = kept.precision();
  row["positives"] = lt.positives;
  row["recall"] = lt.positives ? double(lt.positives_found) / double(lt.positives) : 0.0;
  row["inter_positives"] = lt.inter_positives;
  row["query_recall"] =
      lt.queries_with_positive ? double(lt.queries_found) / double(lt.queries_with_positive) : 0.0;
  row["inter_recall"] =
      lt.inter_positives ? double(lt.inter_found) / double(lt.inter_positives) : 0.0;
  row["overlapping_session_pairs"] = lt.overlapping_session_pairs.size();
  row["overlapping_pairs_connected"] = pairs_connected;
  row["scenes"] = r->graph.scenes.size();
  row["descriptor_ms_per_keyframe"] = r->keyframes.descriptor_ms_per_keyframe;
  row["retrieval_ms_per_query"] = r->stats.retrieval_ms_per_query;
  row["icp_ms_per_loop"] = r->stats.icp_ms_per_loop;
  row["inter_ate_raw_m"] = ate_raw;
  row["inter_ate_rtk_only_m"] = ate_rtk;
  row["inter_ate_root_frame_m"] = ate_root;
  row["inter_ate_rigid_root_m"] = ate_rigid;
  row["offset_where_sessions_meet_rigid_m"] = offset_rigid;
  row["root_frame_refinement_s"] = r->root_frame.seconds;
  row["offset_where_sessions_meet_raw_m"] = offset_raw;
  row["offset_where_sessions_meet_root_m"] = offset_root;
  row["seconds"] = seconds;
  row["keyframes_s"] = r->keyframes_s;
  row["loops_s"] = r->loops_s;
  return row;
}

nlohmann::json pooledRetrievalGrowth(std::vector<place::BtcDescriptor> pool,
                                     const place::BtcConfig& config) {
  std::mt19937 rng(7);
  std::shuffle(pool.begin(), pool.end(), rng);
  const size_t queries = std::min<size_t>(40, pool.size() / 4);
  const size_t n = pool.size() - queries;  // database frames at full size
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> log_size, log_ms;
  for (size_t divisor : {32, 16, 8, 4, 2, 1}) {
    const size_t size = n / divisor;
    if (size < 16) continue;
    place::BtcDatabase db(config);
    for (size_t k = 0; k < size; ++k) db.add(pool[k]);
    db.query(pool[n], [](size_t) { return true; });  // builds the index
    size_t candidates = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t q = 0; q < queries; ++q)
      candidates += db.query(pool[n + q], [](size_t) { return true; }).size();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        double(queries);
    const double per_query = double(candidates) / double(queries);
    rows.push_back(
        {{"database_frames", size}, {"ms_per_query", ms}, {"candidates_per_query", per_query}});
    log_size.push_back(std::log(double(size))), log_ms.push_back(std::log(std::max(ms, 1e-6)));
  }
  // log(time) over log(size): the whole range and its upper half (1 = linear growth).
  return {{"database_frames", n},
          {"queries", queries},
          {"points", rows},
          {"log_log_slope", leastSquaresSlope(log_size, log_ms)},
          {"log_log_slope_upper", leastSquaresSlope(log_size, log_ms, log_size.size() / 2)}};
}

}  // namespace umf::pipeline
