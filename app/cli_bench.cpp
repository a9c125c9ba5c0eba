// bench-loops: the scene-graph stage on simulated presets, scored against their truth, and
// bench-retrieval. The judging and timing are core/pipeline/loop_bench; here: presets, printing.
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
#include "pipeline/loop_bench.h"
#include "pipeline/report_parts.h"
#include "place/btc.h"
#include "sim/presets.h"

namespace umf::cli {
namespace {

nlohmann::json benchPreset(const std::string& name, uint32_t seed, bool quiet,
                           const graph::SceneGraphConfig& config) {
  nlohmann::json row{{"preset", name}};
  auto folders = presetSessions(name, seed, quiet);
  if (!folders) return row["error"] = folders.error(), row;
  auto sessions = loadSessions(*folders);
  if (!sessions) return row["error"] = sessions.error(), row;
  auto progress = terminalProgress(quiet, name + " ");
  row.update(pipeline::judgeSceneGraph(*sessions, config, progress));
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
  pipeline::RunOptions set_options;  // --set: the registry's scene_graph parameters
  set_options.scene_graph = graph::SceneGraphConfig{};
  if (auto set = applySetOption(options, set_options); !set) {
    std::fprintf(stderr, "bench-retrieval: %s\n", set.error().c_str());
    return 2;
  }
  const graph::SceneGraphConfig config = set_options.scene_graph;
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
  const auto growth = pipeline::pooledRetrievalGrowth(std::move(pool), config.btc);
  std::printf("retrieval over %zu pooled keyframes of %zu presets, %zu held-out queries\n",
              growth["database_frames"].get<size_t>(), names.size(),
              growth["queries"].get<size_t>());
  std::printf("%10s %12s %14s\n", "frames", "ms/query", "candidates");
  for (const auto& p : growth["points"])
    std::printf("%10zu %12.2f %14.1f\n", p["database_frames"].get<size_t>(),
                p["ms_per_query"].get<double>(), p["candidates_per_query"].get<double>());
  const double all = growth["log_log_slope"], upper = growth["log_log_slope_upper"];
  std::printf("log-log slope %.2f over the whole range, %.2f over its upper half\n", all, upper);
  const nlohmann::json out{{"presets", names},
                           {"seed", seed},
                           {"points", growth["points"]},
                           {"log_log_slope", all},
                           {"log_log_slope_upper", upper}};
  const std::string json_path = options.valueOr("out", "bench-retrieval.json");
  std::ofstream(json_path) << out.dump(2) << "\n";
  std::printf("written %s\n", json_path.c_str());
  return 0;
}

}  // namespace umf::cli
