// bench-loops: the scene-graph stage on simulated presets, scored against their truth.
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "cli_support.h"
#include "eval/baselines.h"
#include "eval/ground_truth.h"
#include "eval/loop_eval.h"
#include "graph/scene_graph.h"
#include "io/geo.h"
#include "pipeline/report_parts.h"
#include "place/btc.h"
#include "sim/presets.h"

namespace umf::cli {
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
    for (size_t k = 0; k < size; ++k) db.add(set.keyframes[order[k]].descriptor);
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

nlohmann::json benchPreset(const std::string& name, uint32_t seed, bool quiet,
                           const graph::SceneGraphConfig& config) {
  nlohmann::json row{{"preset", name}};
  auto folders = presetSessions(name, seed, quiet);
  if (!folders) return row["error"] = folders.error(), row;
  auto sessions = loadSessions(*folders);
  if (!sessions) return row["error"] = sessions.error(), row;
  std::vector<Trajectory> truth;
  std::optional<io::Geodetic> truth_origin;
  for (const auto& s : *sessions) {
    auto gt = eval::readGroundTruth(s.folder);
    if (!gt) return row["error"] = gt.error().describe(), row;
    truth_origin = gt->enu_origin;
    truth.push_back(gt->poses);
  }
  auto progress = terminalProgress(quiet, name + " ");
  const auto t0 = std::chrono::steady_clock::now();
  auto r = graph::buildSceneGraph(*sessions, config, {}, progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r) return row["error"] = r.error().describe(), row;
  const auto lt = eval::evaluateLoops(r->keyframes, r->loops, truth);
  const auto icp = eval::scoreLoops(r->loops, lt, [](const graph::Loop& l) { return l.verified; });
  const auto kept = eval::scoreLoops(r->loops, lt, [](const graph::Loop& l) { return l.accepted; });

  // Mutual offsets: RTK-only georeference (each session alone) versus the root frame, both
  // compared in the truth's ENU frame after one rigid alignment of the root session.
  const io::EnuFrame truth_frame(*truth_origin);
  const std::vector<Trajectory> rtk_only = eval::rtkOnlyPoses(*sessions, truth_frame);
  std::vector<Trajectory> root, rigid;
  for (size_t s = 0; s < sessions->size(); ++s) {
    const auto& session = (*sessions)[s];
    root.push_back(r->rootPoses(session, int(s)));
    rigid.push_back(r->rigidRootPoses(session, int(s)));
  }
  std::vector<Trajectory> raw;
  for (const auto& session : *sessions) raw.push_back(session.poses);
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
    auto loop = pipeline::loopScoresJson(l);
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

}  // namespace

int benchLoopsCommand(const Options& options) {
  const std::string which = options.valueOr("preset", "small");
  const uint32_t seed = uint32_t(options.integerOr("seed", 1));
  std::vector<std::string> names;
  if (which == "all")
    names = sim::presetNames();
  else
    names.push_back(which);
  const bool quiet = options.has("quiet");
  nlohmann::json table = nlohmann::json::array();
  graph::SceneGraphConfig config;
  // The paper's projection (the largest merged planes) or ours (horizontal, heights above a
  // local ground model), for an A/B on the same data.
  const std::string projection = options.valueOr("projection", "ground");
  if (projection == "largest-planes")
    config.btc.projection = place::ProjectionMode::LargestPlanes;
  else if (projection != "ground") {
    std::fprintf(stderr, "--projection: '%s' is neither 'ground' nor 'largest-planes'\n",
                 projection.c_str());
    return 2;
  }
  pipeline::RunOptions set_options;  // --set: the registry's scene_graph parameters
  set_options.scene_graph = config;
  if (auto set = applySetOption(options, set_options); !set) {
    std::fprintf(stderr, "bench-loops: %s\n", set.error().c_str());
    return 2;
  }
  config = set_options.scene_graph;
  for (const auto& name : names) table.push_back(benchPreset(name, seed, quiet, config));
  std::printf("%-10s %5s %6s %6s %6s %6s %7s %7s %6s %6s %7s %5s %8s %8s %7s %7s %7s %7s\n",
              "preset", "kf", "cand", "desc", "icp", "kept", "P_icp", "P_kept", "recall", "q_rec",
              "pairs", "scn", "desc_ms", "retr_ms", "icp_ms", "ate_raw", "ate_rtk", "ate_root");
  for (const auto& row : table) {
    if (row.contains("error")) {
      std::printf("%-10s error: %s\n", row["preset"].get<std::string>().c_str(),
                  row["error"].get<std::string>().c_str());
      continue;
    }
    std::printf(
        "%-10s %5zu %6zu %6zu %6zu %6zu %7.3f %7.3f %6.3f %6.3f %3zu/%-3zu %5zu %8.1f %8.2f %7.1f "
        "%7.1f %7.2f %7.2f\n",
        row["preset"].get<std::string>().c_str(), row["keyframes"].get<size_t>(),
        row["candidates"].get<size_t>(), row["descriptor_verified"].get<size_t>(),
        row["icp_verified"].get<size_t>(), row["kept_after_ransac"].get<size_t>(),
        row["precision_icp"].get<double>(), row["precision_ransac"].get<double>(),
        row["recall"].get<double>(), row["query_recall"].get<double>(),
        row["overlapping_pairs_connected"].get<size_t>(),
        row["overlapping_session_pairs"].get<size_t>(), row["scenes"].get<size_t>(),
        row["descriptor_ms_per_keyframe"].get<double>(),
        row["retrieval_ms_per_query"].get<double>(), row["icp_ms_per_loop"].get<double>(),
        row["inter_ate_raw_m"].get<double>(), row["inter_ate_rtk_only_m"].get<double>(),
        row["inter_ate_root_frame_m"].get<double>());
  }
  std::printf("\nsessions' mutual offset where they meet (median at true inter loops):\n");
  for (const auto& row : table)
    if (row.contains("offset_where_sessions_meet_root_m"))
      std::printf(
          "%-10s raw odometry frames %.2f m -> rigid root frame %.2f m -> refined %.2f m "
          "(inter-session ATE %.2f -> %.2f -> %.2f m)\n",
          row["preset"].get<std::string>().c_str(),
          row["offset_where_sessions_meet_raw_m"].get<double>(),
          row["offset_where_sessions_meet_rigid_m"].get<double>(),
          row["offset_where_sessions_meet_root_m"].get<double>(),
          row["inter_ate_raw_m"].get<double>(), row["inter_ate_rigid_root_m"].get<double>(),
          row["inter_ate_root_frame_m"].get<double>());
  std::printf("\nretrieval ms/query (one thread) versus database frames:\n");
  for (const auto& row : table) {
    if (!row.contains("retrieval_growth")) continue;
    std::printf("%-10s", row["preset"].get<std::string>().c_str());
    for (const auto& point : row["retrieval_growth"]["points"])
      std::printf("  %zu: %.2f", point["database_frames"].get<size_t>(),
                  point["ms_per_query"].get<double>());
    std::printf("   log-log slope %.2f\n", row["retrieval_growth"]["log_log_slope"].get<double>());
  }
  const std::string json_path = options.valueOr("out", "bench-loops.json");
  std::ofstream(json_path) << table.dump(2) << "\n";
  std::printf("written %s\n", json_path.c_str());
  return 0;
}

namespace {

// The BTC descriptors of a preset's keyframes (keyframes and descriptors only, no loops).
tl::expected<std::vector<place::BtcDescriptor>, std::string> presetDescriptors(
    const std::string& name, uint32_t seed, bool quiet, const graph::SceneGraphConfig& config) {
  auto folders = presetSessions(name, seed, quiet);
  if (!folders) return tl::unexpected(folders.error());
  auto sessions = loadSessions(*folders);
  if (!sessions) return tl::unexpected(sessions.error());
  auto progress = terminalProgress(quiet, name + " keyframes ");
  auto set = graph::buildKeyframes(*sessions, config.keyframes, config.btc, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!set) return tl::unexpected(set.error().describe());
  std::vector<place::BtcDescriptor> out;
  for (auto& kf : set->keyframes) out.push_back(std::move(kf.descriptor));
  return out;
}

std::vector<std::string> presetList(const std::string& which) {
  if (which == "all") return sim::scenePresetNames();
  std::vector<std::string> names;
  for (size_t start = 0; start <= which.size();) {
    const size_t comma = std::min(which.find(',', start), which.size());
    if (comma > start) names.push_back(which.substr(start, comma - start));
    start = comma + 1;
  }
  return names;
}

}  // namespace

// bench-retrieval: one database pooled from the keyframes of several presets (thousands of
// real descriptors, where one preset has a few hundred), the query time per size. The queries
// are held out of the database, so none finds itself.
int benchRetrievalCommand(const Options& options) {
  const uint32_t seed = uint32_t(options.integerOr("seed", 5));
  const auto names = presetList(options.valueOr("preset", "all"));
  const bool quiet = options.has("quiet");
  const graph::SceneGraphConfig config;
  std::vector<place::BtcDescriptor> pool;
  for (const auto& name : names) {
    auto descriptors = presetDescriptors(name, seed, quiet, config);
    if (!descriptors) {
      std::fprintf(stderr, "bench-retrieval: %s: %s\n", name.c_str(), descriptors.error().c_str());
      return 1;
    }
    for (auto& d : *descriptors) pool.push_back(std::move(d));
  }
  if (pool.size() < 64) {
    std::fprintf(stderr, "bench-retrieval: %zu keyframes, too few to measure growth\n",
                 pool.size());
    return 1;
  }
  std::mt19937 rng(7);
  std::shuffle(pool.begin(), pool.end(), rng);
  const size_t queries = std::min<size_t>(40, pool.size() / 4);
  const size_t n = pool.size() - queries;  // database frames at full size
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> log_size, log_ms;
  std::printf("retrieval over %zu pooled keyframes of %zu presets, %zu held-out queries\n", n,
              names.size(), queries);
  std::printf("%10s %12s %14s\n", "frames", "ms/query", "candidates");
  for (size_t divisor : {32, 16, 8, 4, 2, 1}) {
    const size_t size = n / divisor;
    if (size < 16) continue;
    place::BtcDatabase db(config.btc);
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
    std::printf("%10zu %12.2f %14.1f\n", size, ms, per_query);
    rows.push_back(
        {{"database_frames", size}, {"ms_per_query", ms}, {"candidates_per_query", per_query}});
    log_size.push_back(std::log(double(size))), log_ms.push_back(std::log(std::max(ms, 1e-6)));
  }
  // log(time) over log(size): the whole range and its upper half (1 = linear growth).
  const double all = leastSquaresSlope(log_size, log_ms);
  const double upper = leastSquaresSlope(log_size, log_ms, log_size.size() / 2);
  std::printf("log-log slope %.2f over the whole range, %.2f over its upper half\n", all, upper);
  const nlohmann::json out{{"presets", names},
                           {"seed", seed},
                           {"points", rows},
                           {"log_log_slope", all},
                           {"log_log_slope_upper", upper}};
  const std::string json_path = options.valueOr("out", "bench-retrieval.json");
  std::ofstream(json_path) << out.dump(2) << "\n";
  std::printf("written %s\n", json_path.c_str());
  return 0;
}

}  // namespace umf::cli
