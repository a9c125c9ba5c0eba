// ablation: the paper's ablation table on simulated presets, plus two baselines; and eval.
// The columns are computed by core/pipeline/ablation; here: presets, variants, printing.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "eval/ground_truth.h"
#include "eval/map_assembly.h"
#include "eval/trajectory_eval.h"
#include "io/pcd.h"
#include "pipeline/ablation.h"
#include "pipeline/report_parts.h"
#include "pipeline/run.h"
#include "sim/presets.h"

namespace umf::cli {
namespace {

tl::expected<std::vector<pipeline::AblationVariant>, std::string> parseVariants(
    const std::string& text, const pipeline::RunOptions& base) {
  std::vector<pipeline::AblationVariant> out;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find(';', start), text.size());
    const std::string entry = text.substr(start, end - start);
    start = end + 1;
    if (entry.empty()) continue;
    const size_t colon = entry.find(':');
    if (colon == std::string::npos || colon == 0)
      return tl::unexpected("--variants " + entry + ": expected name:group.name=value,...");
    pipeline::AblationVariant v{entry.substr(0, colon), base};
    if (auto ok = applySetList(entry.substr(colon + 1), v.options); !ok)
      return tl::unexpected("--variants " + v.name + ": " + ok.error());
    out.push_back(std::move(v));
  }
  return out;
}

nlohmann::json ablationPreset(const std::string& name, uint32_t seed, bool quiet,
                              const pipeline::RunOptions& base,
                              const std::vector<pipeline::AblationVariant>& variants) {
  nlohmann::json out{{"preset", name}, {"seed", seed}, {"columns", nlohmann::json::array()}};
  auto folders = presetSessions(name, seed, quiet);
  if (!folders) return out["error"] = folders.error(), out;
  auto sessions = loadSessions(*folders);
  if (!sessions) return out["error"] = sessions.error(), out;
  auto progress = terminalProgress(quiet, name + " ");
  // Raw timestamps with the whole leap seconds a user would correct by hand: the preset's
  // nominal GNSS-minus-LiDAR epoch shift, not the per-session clock offset.
  out.update(pipeline::ablationColumns(*sessions, sim::preset(name)->rtk.epoch_shift_s, base,
                                       variants, progress));
  if (!quiet) std::fprintf(stderr, "\n");
  return out;
}

void printAblation(const nlohmann::json& row) {
  std::printf("\n%s (seed %u)\n", row["preset"].get<std::string>().c_str(),
              row["seed"].get<uint32_t>());
  if (row.contains("error")) {
    std::printf("  error: %s\n", row["error"].get<std::string>().c_str());
    return;
  }
  std::printf("  %-18s %8s %7s %8s %9s %7s %8s %8s\n", "column", "AWD_m", "SCS", "ATE_m",
              "ATE_al_m", "RPE_%", "time_s", "RSS_MB");
  for (const auto& c : row["columns"])
    std::printf("  %-18s %8.4f %7.4f %8.3f %9.3f %7.3f %8.1f %8.0f\n",
                c["column"].get<std::string>().c_str(), c["awd_m"].get<double>(),
                c["scs"].get<double>(), c["ate_m"].get<double>(), c["ate_aligned_m"].get<double>(),
                c["rpe_percent"].get<double>(), c["seconds"].get<double>(),
                c["peak_rss_mb"].get<double>());
}

}  // namespace

int ablationCommand(const Options& options) {
  const std::string which = options.valueOr("preset", "small");
  const uint32_t seed = uint32_t(options.integerOr("seed", 1));
  std::vector<std::string> names;
  if (which == "all")
    names = sim::scenePresetNames();
  else
    names.push_back(which);
  const bool quiet = options.has("quiet");
  pipeline::RunOptions base;  // every column's parameters: the defaults and --set
  if (auto set = applySetOption(options, base); !set) {
    std::fprintf(stderr, "ablation: %s\n", set.error().c_str());
    return 2;
  }
  auto variants = parseVariants(options.valueOr("variants", ""), base);
  if (!variants) {
    std::fprintf(stderr, "ablation: %s\n", variants.error().c_str());
    return 2;
  }
  nlohmann::json table = nlohmann::json::array();
  for (const auto& name : names) {
    table.push_back(ablationPreset(name, seed, quiet, base, *variants));
    printAblation(table.back());
    std::fflush(stdout);
  }
  const std::string path = options.valueOr("out", "ablation.json");
  std::ofstream(path) << table.dump(2) << "\n";
  std::printf("written %s\n", path.c_str());
  return 0;
}

int evalCommand(const Options& options) {
  // eval <session folders...> --poses DIR: a run's poses/<name>.txt against ground_truth/.
  const auto dir = options.value("poses");
  if (!dir || options.positional.empty()) {
    std::fprintf(stderr, "eval: session folders and --poses DIR (a run's poses/) are required\n");
    return 2;
  }
  auto sessions = loadSessions(options.positional);
  if (!sessions) {
    std::fprintf(stderr, "eval: %s\n", sessions.error().c_str());
    return 1;
  }
  const auto origin = io::defaultProjectOrigin(*sessions);
  if (!origin) {
    std::fprintf(stderr, "eval: no RTK: the project frame is undefined\n");
    return 1;
  }
  const io::EnuFrame project(*origin);
  auto truth = eval::readSurveyTruth(*sessions, project, false);
  if (!truth) {
    std::fprintf(stderr, "eval: %s\n", truth.error().describe().c_str());
    return 1;
  }
  auto run_poses = readRunPoses(*sessions, *dir);
  if (!run_poses) {
    std::fprintf(stderr, "eval: %s\n", run_poses.error().c_str());
    return 1;
  }
  const std::vector<Trajectory>& poses = *run_poses;
  if (truth->reference.empty()) {
    // Simulated without a reference map (the scale benchmark): the trajectory figures alone.
    const auto e = eval::trajectoryError(poses, truth->poses);
    nlohmann::json j = {{"label", "poses"},
                        {"ate_m", e.ate_m},
                        {"ate_aligned_m", e.ate_aligned_m},
                        {"ate_max_m", e.ate_max_m},
                        {"rpe_percent", e.rpe_percent},
                        {"poses", e.poses},
                        {"map_metrics", "no ground_truth/map.pcd: AWD and SCS not computed"}};
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  auto cache = eval::loadScanCache(*sessions, 2);
  if (!cache) {
    std::fprintf(stderr, "eval: %s\n", cache.error().describe().c_str());
    return 1;
  }
  const auto c = pipeline::mapColumn("poses", poses, *truth, *cache, 0.0);
  const auto f = pipeline::mapColumn("truth_poses", truth->poses, *truth, *cache, 0.0);
  std::printf("%s\n%s\n", c.dump().c_str(), f.dump().c_str());
  return 0;
}

}  // namespace umf::cli
