// ablation: the paper's ablation table on simulated presets, plus two baselines; and eval.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "common/rigid_align.h"
#include "eval/ground_truth.h"
#include "eval/map_assembly.h"
#include "eval/map_eval.h"
#include "eval/trajectory_eval.h"
#include "io/pcd.h"
#include "pipeline/report_parts.h"
#include "pipeline/run.h"
#include "sim/presets.h"

namespace umf::cli {
namespace {

using Clock = std::chrono::steady_clock;

// Poses in an odometry frame (LiDAR-only) are brought to ENU by the best rigid fit to the
// truth: the most favourable georeference such a result could get.
std::vector<Trajectory> alignedToTruth(const std::vector<Trajectory>& poses,
                                       const eval::SurveyTruth& truth) {
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t s = 0; s < poses.size(); ++s)
    for (size_t i = 0; i < poses[s].size(); i += 5)
      src.push_back(poses[s][i].T_world_body.translation()),
          dst.push_back(truth.poses[s][i].T_world_body.translation());
  const auto fit = rigidAlign(src, dst, AlignMode::Full);
  auto out = poses;
  for (auto& t : out)
    for (auto& p : t) p.T_world_body = fit.T_dst_src * p.T_world_body;
  return out;
}

nlohmann::json column(const std::string& name, const std::vector<Trajectory>& poses,
                      const eval::SurveyTruth& truth, const eval::ScanCache& cache,
                      double seconds) {
  const auto map = eval::assembleMap(cache, poses, Eigen::Isometry3d::Identity(), 0.2);
  const auto m = eval::evaluateMap(map, truth.reference);
  const auto e = eval::trajectoryError(poses, truth.poses);
  return {{"column", name},
          {"awd_m", m.awd_m},
          {"scs", m.scs},
          {"voxels", m.voxels_compared},
          {"ate_m", e.ate_m},
          {"ate_aligned_m", e.ate_aligned_m},
          {"rpe_percent", e.rpe_percent},
          {"seconds", seconds},
          {"peak_rss_mb", peakRssMb()}};
}

// What each scene's fine stage did, step by step (why a step was dropped, the thickness).
nlohmann::json fineSteps(const pipeline::RunResult& run) {
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& scene : run.scenes) {
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& step : scene.fine) steps.push_back(pipeline::stepJson(step));
    scenes.push_back({{"scene", scene.id}, {"steps", steps}});
  }
  return scenes;
}

/// A named parameter variant of the full method ("name:group.k=v,group.k=v").
struct Variant {
  std::string name;
  pipeline::RunOptions options;
};

tl::expected<std::vector<Variant>, std::string> parseVariants(const std::string& text,
                                                              const pipeline::RunOptions& base) {
  std::vector<Variant> out;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = std::min(text.find(';', start), text.size());
    const std::string entry = text.substr(start, end - start);
    start = end + 1;
    if (entry.empty()) continue;
    const size_t colon = entry.find(':');
    if (colon == std::string::npos || colon == 0)
      return tl::unexpected("--variants " + entry + ": expected name:group.name=value,...");
    Variant v{entry.substr(0, colon), base};
    if (auto ok = applySetList(entry.substr(colon + 1), v.options); !ok)
      return tl::unexpected("--variants " + v.name + ": " + ok.error());
    out.push_back(std::move(v));
  }
  return out;
}

nlohmann::json ablationPreset(const std::string& name, uint32_t seed, bool quiet,
                              const pipeline::RunOptions& base,
                              const std::vector<Variant>& variants) {
  nlohmann::json out{{"preset", name}, {"seed", seed}, {"columns", nlohmann::json::array()}};
  auto folders = presetSessions(name, seed, quiet);
  if (!folders) return out["error"] = folders.error(), out;
  auto sessions = loadSessions(*folders);
  if (!sessions) return out["error"] = sessions.error(), out;
  auto progress = terminalProgress(quiet, name + " ");
  auto t0 = Clock::now();
  pipeline::RunOptions full = base;
  auto with_st = pipeline::runPipeline(*sessions, full, progress);
  if (!with_st) return out["error"] = with_st.error().describe(), out;
  const double full_s = secondsSince(t0);
  const io::EnuFrame project(with_st->origin);
  auto truth = eval::readSurveyTruth(*sessions, project);
  if (!truth) return out["error"] = truth.error().describe(), out;
  auto cache = eval::loadScanCache(*sessions, 2);
  if (!cache) return out["error"] = cache.error().describe(), out;
  const double sg_s = with_st->timings_s["scene_graph"];

  pipeline::RunOptions no_st = base;
  no_st.time_alignment = false, no_st.until = pipeline::Stage::Coarse;
  // Raw timestamps with the whole leap seconds a user would correct by hand: the preset's
  // nominal GNSS-minus-LiDAR epoch shift, not the per-session clock offset.
  no_st.nominal_clock_offset_s = sim::preset(name)->rtk.epoch_shift_s;
  no_st.precomputed_scene_graph = &with_st->scene_graph;
  no_st.precomputed_own_rtk = &with_st->own_rtk;
  t0 = Clock::now();
  auto without_st = pipeline::runPipeline(*sessions, no_st, progress);
  const double no_st_s = secondsSince(t0) + sg_s;
  // Raw: the sessions merged by their rigid session-pair transforms alone, as the paper's
  // baseline has them (the same scene graph without the loop-only root-frame refinement).
  pipeline::RunOptions rigid = no_st;
  rigid.scene_graph.graph.refine_root_frame = false, rigid.until = pipeline::Stage::Rtk;
  auto rigid_root = pipeline::runPipeline(*sessions, rigid, progress);
  pipeline::RunOptions lidar = base;
  lidar.use_rtk = false, lidar.until = pipeline::Stage::Coarse;
  // LiDAR-only: the scene graph without what RTK gave it (proposed loops, the RTK gate),
  // RANSAC and the session graph resolved again from the descriptor's loops alone.
  graph::SceneGraphResult lidar_graph = with_st->scene_graph;
  std::erase_if(lidar_graph.loops, [](const graph::Loop& l) { return l.rtk_proposed; });
  lidar_graph.rtk_prior = {};
  lidar.precomputed_scene_graph = &lidar_graph;
  t0 = Clock::now();
  auto lidar_only = pipeline::runPipeline(*sessions, lidar, progress);
  const double lidar_s = secondsSince(t0) + sg_s;
  if (!quiet) std::fprintf(stderr, "\n");
  if (!without_st || !lidar_only || !rigid_root) return out["error"] = "a baseline run failed", out;
  // RTK-only: each session alone, its odometry fitted to its own RTK (start-up window).
  t0 = Clock::now();
  std::vector<Trajectory> rtk_only;
  for (const auto& s : *sessions) {
    auto a = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, project);
    Trajectory t = s.poses;
    if (a.ok)
      for (auto& p : t) p.T_world_body = a.T_root_enu.inverse() * p.T_world_body;
    rtk_only.push_back(std::move(t));
  }
  const double rtk_s = secondsSince(t0);
  const double raw_s = sg_s + with_st->timings_s["rtk"];
  auto& cols = out["columns"];
  // Raw: the rigid scene-graph placement, georeferenced by the SVD on raw timestamps; then
  // the product's initialisation (rigid, then bent by the loops) georeferenced the same way.
  cols.push_back(column("raw", rigid_root->initial_poses, *truth, *cache, raw_s));
  cols.push_back(column("root_frame", without_st->initial_poses, *truth, *cache, raw_s));
  cols.push_back(column("coarse_without_st", without_st->poses, *truth, *cache, no_st_s));
  cols.push_back(column("coarse_with_st", with_st->coarse_poses, *truth, *cache,
                        raw_s + with_st->timings_s["coarse"]));
  cols.push_back(column("coarse_fine", with_st->poses, *truth, *cache, full_s));
  cols.back()["fine_steps"] = fineSteps(*with_st);
  cols.push_back(
      column("lidar_only", alignedToTruth(lidar_only->poses, *truth), *truth, *cache, lidar_s));
  cols.push_back(column("rtk_only", rtk_only, *truth, *cache, rtk_s));
  cols.push_back(column("truth_poses", truth->poses, *truth, *cache, 0.0));
  // Variants of the full method on the same scene graph: RTK alignment, coarse and fine again.
  for (const auto& v : variants) {
    pipeline::RunOptions options = v.options;
    options.until = pipeline::Stage::Fine;
    options.precomputed_scene_graph = &with_st->scene_graph;
    options.precomputed_own_rtk = &with_st->own_rtk;
    t0 = Clock::now();
    auto run = pipeline::runPipeline(*sessions, options, progress);
    if (!run) {
      out["variant_errors"][v.name] = run.error().describe();
      continue;
    }
    cols.push_back(
        column("fine[" + v.name + "]", run->poses, *truth, *cache, secondsSince(t0) + sg_s));
    cols.back()["fine_steps"] = fineSteps(*run);
    cols.push_back(column("coarse[" + v.name + "]", run->coarse_poses, *truth, *cache,
                          secondsSince(t0) + sg_s));
  }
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
  const auto c = column("poses", poses, *truth, *cache, 0.0);
  const auto f = column("truth_poses", truth->poses, *truth, *cache, 0.0);
  std::printf("%s\n%s\n", c.dump().c_str(), f.dump().c_str());
  return 0;
}

}  // namespace umf::cli
