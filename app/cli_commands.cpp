#include "cli_commands.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_options.h"
#include "cli_support.h"
#include "eval/gp_coverage.h"
#include "eval/ground_truth.h"
#include "eval/trajectory_eval.h"
#include "export/map_export.h"
#include "export/trajectory_export.h"
#include "io/session.h"
#include "io/tum.h"
#include "pipeline/input_check.h"
#include "pipeline/rtk_json.h"
#include "pipeline/workspace.h"
#include "rtk/time_alignment.h"
#include "sim/presets.h"
#include "sim/survey.h"

namespace umf::cli {

void printUsage(std::FILE* out) {
  std::fprintf(
      out,
      "usage: uav-mapfusion-cli <command> [options]\n"
      "\n"
      "commands:\n"
      "  presets                          list the simulator presets\n"
      "  demo-project --out DIR           the GUI's built-in demo project (simulated into DIR\n"
      "                                   once); prints its project file\n"
      "  simulate --preset NAME [--seed N] [--sessions K] [--scale K] [--no-reference-map]\n"
      "           --out DIR              write a simulated multi-session survey; --scale:\n"
      "                                   K x longer flights over a K x larger area at the\n"
      "                                   same density\n"
      "  export <session folders...> --out DIR [--poses truth|odometry] [--crs utm|enu]\n"
      "         [--stride N] [--per-session] [--formats las,ply] [--no-ply] [--no-las]\n"
      "                                   write the map placed with the given poses\n"
      "  rtk-align <session folders...> [--no-time-alignment] [--json]\n"
      "                                   RTK time offset, GP and RTK-to-scene transform per\n"
      "                                   session (each in its own odometry frame); compares\n"
      "                                   with ground_truth/ when present\n"
      "  run <project.json | session folders... | --preset NAME [--seed N]> --out DIR\n"
      "      [--until STAGE] [--no-rtk] [--set group.name=value,...]\n"
      "      [--no-time-alignment] [--no-map] [--formats las,ply] [--crs utm|enu] [--stride N]\n"
      "      [--quiet] [--json]\n"
      "                                   the whole pipeline: scene graph, RTK alignment,\n"
      "                                   coarse and fine optimisation, map (LAS unless\n"
      "                                   --formats says otherwise) and report.json with\n"
      "                                   every sub-stage's wall / CPU time (also printed);\n"
      "                                   STAGE: import|scene_graph|rtk|coarse|fine\n"
      "  ablation --preset NAME|all [--seed N] [--set group.name=value,...] [--out FILE.json]\n"
      "           [--variants \"NAME:group.name=value,...;NAME:...\"] (extra columns: the full\n"
      "           method with these parameters on the same scene graph)\n"
      "                                   Raw / coarse w/o ST / w/ ST / +fine / LiDAR-only /\n"
      "                                   RTK-only / true poses: AWD, SCS, ATE, RPE, time\n"
      "  robustness [--count N] [--seed S] [--first K] [--out FILE.json] [--quiet]\n"
      "             [--simulate-only]\n"
      "                                   the randomized proving ground: N surveys unlike the\n"
      "                                   presets, each run end to end against its truth;\n"
      "                                   prints worst / p95 / median per metric\n"
      "  robustness --faults [--preset NAME] [--seed N] [--out FILE.json]\n"
      "                                   one session's clock offset made wrong (0.5-10 s) or\n"
      "                                   its RTK biased (1-20 m): the others' ATE and its flag\n"
      "  check <paths...> [--json]        reads each input with its reader (session folder and\n"
      "                                   every scan, .pcd, .txt poses, RTK .csv, .nmea, .bag,\n"
      "                                   .las, project .json): what it holds, what is dropped,\n"
      "                                   the first error with file and line; exit 1 on any\n"
      "  eval <session folders...> --poses DIR\n"
      "                                   a run's poses against ground_truth/\n"
      "  checkpoints <session folders...> --poses DIR --checkpoints FILE [--stride N] [--json]\n"
      "                                   the map made by a run's poses against surveyed\n"
      "                                   checkpoints: dz per point, RMSE_V / RMSE_H / RMSE_3D\n"
      "                                   (ASPRS Edition 2, checkpoint accuracy folded in)\n"
      "  report <run folder | report.json> --out FILE.pdf|FILE.html [--class-v M] [--class-h M]\n"
      "         [--title NAME]           the accuracy report to hand over: warnings, checkpoint\n"
      "                                   RMSE_V / RMSE_H / RMSE_3D against the accuracy class,\n"
      "                                   sessions and RTK, loops, strip overlap, processing\n"
      "  bench-loops --preset NAME|all [--seed N] [--projection ground|largest-planes]\n"
      "              [--out FILE.json]\n"
      "                                   the scene graph on simulated presets vs their truth\n"
      "  bench-retrieval [--preset NAME,NAME,...|all] [--seed N] [--set group.name=value,...]\n"
      "                  [--out FILE.json]\n"
      "                                   BTC query time versus database size over the pooled\n"
      "                                   keyframes of several presets\n"
      "  bench-cancel [--preset NAME] [--seed N] [--trials K] [--stage STAGE] [--out FILE.json]\n"
      "                                   Cancel at K random moments inside each stage: time\n"
      "                                   until the worker stops (median / max per stage)\n"
      "  batch <project.json> --out DIR [--engine local|slurm] [--submit] [--status]\n"
      "        [--loop-parts N] [--tiles N] [--tile-size M] [--tile-set M] [--cache DIR]\n"
      "        [--partition P] [--account A]\n"
      "        [--solve-cpus K] [--crs utm|enu] [--stride N]\n"
      "                                   the pipeline as resumable steps on a cache: here\n"
      "                                   one after the other, or as Slurm job arrays\n"
      "                                   chained by afterok (--submit submits them); only\n"
      "                                   steps whose output is missing run; --status says\n"
      "                                   which are done (exit 0 when all are)\n"
      "  prepare <project.json> --session ID --out DIR [--cache DIR]\n"
      "  verify-loops <project.json> --part i/N --out DIR [--cache DIR]\n"
      "  solve <project.json> --out DIR [--loop-parts N] [--cache DIR]\n"
      "  export <project.json> --tile i/N --out DIR [--cache DIR] [--tile-size M]\n"
      "  merge-tiles <project.json> --out DIR [--tiles N] [--tile-set M] [--cache DIR]\n"
      "                                   one step of the batch workflow (what its jobs run)\n"
      "  --version                        versions of the engine's libraries\n"
      "\n"
      "--set takes the parameter names of the project file and the GUI's parameter tab,\n"
      "e.g. --set fine.max_iterations=3,coarse.rtk_wander_correlation_s=10\n");
}

namespace {

int checkCommand(const Options& options) {
  if (options.positional.empty()) {
    std::fprintf(stderr, "check: give the files or session folders to check\n");
    return 2;
  }
  nlohmann::json report = nlohmann::json::array();
  bool all_ok = true;
  for (const auto& path : options.positional) {
    const pipeline::InputCheck c = pipeline::checkInput(path);
    all_ok = all_ok && c.ok;
    if (options.has("json")) {
      report.push_back({{"path", c.path},
                        {"kind", c.kind},
                        {"ok", c.ok},
                        {"summary", c.summary},
                        {"warnings", c.warnings},
                        {"error", c.ok ? "" : c.error.describe()}});
      continue;
    }
    for (const auto& w : c.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (c.ok)
      std::printf("ok: %s (%s): %s\n", c.path.c_str(), c.kind.c_str(), c.summary.c_str());
    else
      std::fprintf(stderr, "error: %s\n", c.error.describe().c_str());
  }
  if (options.has("json")) std::printf("%s\n", report.dump(2).c_str());
  return all_ok ? 0 : 1;
}

int demoProjectCommand(const Options& options) {
  const auto out = options.value("out");
  if (!out) {
    std::fprintf(stderr, "demo-project: --out DIR is required\n");
    return 2;
  }
  auto progress = terminalProgress(options.has("quiet"), "simulating ");
  auto path = pipeline::ensureDemoProject(*out, progress);
  if (!path) {
    std::fprintf(stderr, "\ndemo-project: %s\n", path.error().describe().c_str());
    return 1;
  }
  std::printf("%s\n", path->c_str());
  return 0;
}

int listPresets(const Options&) {
  auto names = sim::presetNames();
  for (const auto& name : sim::benchmarkPresetNames()) names.push_back(name);
  for (const auto& name : names) {
    const auto p = sim::preset(name);
    std::printf("%-11s %s\n", name.c_str(), p->character.c_str());
  }
  return 0;
}

int simulate(const Options& options) {
  const auto out = options.value("out");
  if (!out) {
    std::fprintf(stderr, "simulate: --out DIR is required\n");
    return 2;
  }
  auto preset = sim::preset(options.valueOr("preset", "small"));
  if (preset && options.value("scale"))
    preset = sim::scaledPreset(*preset, options.numberOr("scale", 1.0));
  if (!preset) {
    std::fprintf(stderr, "simulate: %s\n", preset.error().describe().c_str());
    return 2;
  }
  sim::SurveyOptions survey;
  survey.seed = uint32_t(options.integerOr("seed", 1));
  survey.sessions = int(options.integerOr("sessions", 0));
  survey.write_reference_map = !options.has("no-reference-map");
  const bool quiet = options.has("quiet");
  ProgressSink progress([quiet](double fraction, const std::string& message) {
    if (!quiet) std::fprintf(stderr, "\r[%3d%%] %-60s", int(fraction * 100), message.c_str());
  });
  auto result = sim::simulateSurvey(*preset, survey, *out, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!result) {
    std::fprintf(stderr, "simulate: %s\n", result.error().describe().c_str());
    return 1;
  }
  std::printf("preset %s, seed %u: %zu sessions in %.1f s -> %s\n", preset->name.c_str(),
              survey.seed, result->sessions.size(), result->seconds, out->c_str());
  std::printf("%-10s %6s %10s %6s %9s %12s %12s %12s\n", "session", "scans", "points", "rtk",
              "path_m", "raw_ate_m", "raw_ate_max", "rtk_offset_s");
  for (const auto& s : result->sessions)
    std::printf("%-10s %6zu %10zu %6zu %9.1f %12.3f %12.3f %12.4f\n", s.name.c_str(), s.scans,
                s.points, s.rtk_samples, s.path_length_m, s.raw_ate_m, s.raw_ate_max_m,
                s.rtk_time_offset_s);
  return 0;
}

int exportMapCommand(const Options& options) {
  if (options.value("tile")) return exportTileCommand(options);  // a workflow's map part
  const auto out = options.value("out");
  if (!out || options.positional.empty()) {
    std::fprintf(stderr, "export: session folders and --out DIR are required\n");
    return 2;
  }
  auto sessions = loadSessions(options.positional);
  if (!sessions) {
    std::fprintf(stderr, "export: %s\n", sessions.error().c_str());
    return 1;
  }
  const bool truth = options.valueOr("poses", "truth") == "truth";
  std::optional<io::Geodetic> origin;
  std::vector<Trajectory> poses;
  std::vector<double> offsets;
  for (const auto& s : *sessions) {
    if (!truth) {
      poses.push_back(s.poses), offsets.push_back(0.0);
      continue;
    }
    auto gt = eval::readGroundTruth(s.folder);
    if (!gt) {
      std::fprintf(stderr, "export: %s\n", gt.error().describe().c_str());
      return 1;
    }
    origin = gt->enu_origin;  // the sessions' truths share one frame
    poses.push_back(std::move(gt->poses)), offsets.push_back(gt->rtk_time_offset_s);
  }
  const auto inputs = exporter::mapInputs(*sessions, poses, offsets);
  if (!origin) origin = io::defaultProjectOrigin(*sessions);
  if (!origin) {
    std::fprintf(stderr, "export: no RTK and no enu_origin: cannot georeference\n");
    return 1;
  }
  exporter::MapExportOptions mo;
  mo.crs = options.valueOr("crs", "utm") == "enu" ? exporter::CrsChoice::LocalEnu
                                                  : exporter::CrsChoice::Utm;
  mo.per_session = options.has("per-session");
  if (auto formats = applyFormatsOption(options, "las,ply", mo); !formats) {
    std::fprintf(stderr, "export: %s\n", formats.error().c_str());
    return 2;
  }
  mo.write_ply = mo.write_ply && !options.has("no-ply");
  mo.write_las = mo.write_las && !options.has("no-las");
  mo.scan_stride = int(options.integerOr("stride", 1));
  std::filesystem::create_directories(*out);
  const bool quiet = options.has("quiet");
  ProgressSink progress([quiet](double fraction, const std::string& message) {
    if (!quiet) std::fprintf(stderr, "\r[%3d%%] %-50s", int(fraction * 100), message.c_str());
  });
  const auto started = std::chrono::steady_clock::now();
  auto result = exporter::exportMap(inputs, io::EnuFrame(*origin), mo, *out + "/map", progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!result) {
    std::fprintf(stderr, "export: %s\n", result.error().describe().c_str());
    return 1;
  }
  std::filesystem::create_directories(*out + "/poses");
  for (const auto& in : inputs)
    if (auto ok = exporter::exportTrajectory(in.poses_enu, io::EnuFrame(*origin),
                                             *out + "/poses/" + in.session->info.name);
        !ok) {
      std::fprintf(stderr, "export: %s\n", ok.error().describe().c_str());
      return 1;
    }
  std::printf("exported %llu points in %.1f s, CRS %s\n", (unsigned long long)result->points,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
              result->crs_name.c_str());
  for (const auto& f : result->files) std::printf("  %s\n", f.c_str());
  std::printf("  %s/poses/<session>.txt|.csv\n", out->c_str());
  return 0;
}

nlohmann::json coverageByKind(const eval::GpCoverage& cover) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [kind, n] : cover.by_kind)
    out[kind] = {{"coverage", double(n.inside) / double(n.axes)}, {"scans", n.axes / 3}};
  return out;
}

int rtkAlignCommand(const Options& options) {
  auto sessions = loadSessions(options.positional);
  if (!sessions) {
    std::fprintf(stderr, "rtk-align: %s\n", sessions.error().c_str());
    return 1;
  }
  const auto origin = io::defaultProjectOrigin(*sessions);
  if (!origin) {
    std::fprintf(stderr, "rtk-align: no RTK in the root session: nothing to align\n");
    return 1;
  }
  const io::EnuFrame frame(*origin);
  rtk::TimeAlignmentConfig config;
  config.estimate_offset = !options.has("no-time-alignment");
  if (const auto window = options.value("refine-window"))
    config.refine_window_s = options.numberOr("refine-window", 0);
  nlohmann::json report = nlohmann::json::array();
  std::printf("%-10s %9s %12s %12s %12s %9s %9s %8s %8s %9s %9s %8s %12s %9s %8s %4s %7s %s\n",
              "session", "samples", "offset_dtw", "offset_ref", "truth", "dtw_err_ms", "ref_err_ms",
              "rmse_m", "fixed_m", "cover_2s", "var_gap", "var_ok", "offset_used", "used_err_ms",
              "sigma_ms", "win", "check_x", "chosen / status");
  for (const auto& s : *sessions) {
    const auto started = std::chrono::steady_clock::now();
    auto r = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, frame, config);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (!r.ok) {
      std::printf("%-10s %s\n", s.info.name.c_str(), r.message.c_str());
      continue;
    }
    const auto gt = eval::readGroundTruth(s.folder);
    const bool truth_present = gt.has_value();
    const eval::GroundTruth truth = gt ? *gt : eval::GroundTruth{};
    eval::GpCoverage cover{NAN, {}, 0, 0, NAN, NAN};
    if (truth_present && truth.poses.size() == r.predictions.size()) {
      // Truth positions expressed in the project ENU frame, compared with the GP's 2σ band.
      Trajectory truth_enu = truth.poses;
      const Eigen::Isometry3d T = eval::enuToEnu(io::EnuFrame(truth.enu_origin), frame);
      for (auto& p : truth_enu) p.T_world_body = T * p.T_world_body;
      cover = eval::gpCoverage(r.predictions, truth_enu);
    }
    std::printf(
        "%-10s %9zu %12.4f %12.4f %12.4f %9.1f %9.1f %8.3f %8.3f %9.3f %9.4f %8.5f "
        "%12.4f %9.1f %8.1f %4zu %7.1f %s%s\n",
        s.info.name.c_str(), r.samples_used, r.offset_dtw_s, r.offset_refined_s,
        truth_present ? truth.rtk_time_offset_s : NAN,
        truth_present ? 1000 * std::abs(r.offset_dtw_s - truth.rtk_time_offset_s) : NAN,
        truth_present ? 1000 * std::abs(r.offset_refined_s - truth.rtk_time_offset_s) : NAN,
        r.residual_rmse_m, r.residual_fixed_rmse_m, cover.coverage_2sigma,
        cover.mean_h_variance_gap_m2, cover.mean_h_variance_outside_m2, r.offset_s,
        truth_present ? 1000 * std::abs(r.offset_s - truth.rtk_time_offset_s) : NAN,
        1000 * r.offset_sigma_s, r.clock.window_offsets_s.size(), r.check.ratio,
        r.clock.chosen.c_str(), r.rejected ? " REJECTED" : (r.check.suspect ? " suspect" : ""));
    report.push_back({{"name", s.info.name},
                      {"time_offset_dtw_s", r.offset_dtw_s},
                      {"time_offset_s", r.offset_s},
                      {"truth_offset_s", truth_present ? truth.rtk_time_offset_s : NAN},
                      {"gp",
                       {{"length_s", r.gp.hyper.length_s},
                        {"sigma_f_m", r.gp.hyper.sigma_f_m},
                        {"lambda", r.gp.hyper.lambda},
                        {"log_likelihood", r.gp.log_likelihood}}},
                      {"time_offset_sigma_s", r.offset_sigma_s},
                      {"clock_search", pipeline::clockEvidenceJson(r.clock)},
                      {"rtk_check", pipeline::selfCheckJson(r.check)},
                      {"rejected", r.rejected},
                      {"rtk_to_scene_rmse_m", r.residual_rmse_m},
                      {"rtk_to_scene_fixed_rmse_m", r.residual_fixed_rmse_m},
                      {"yaw_only", r.yaw_only},
                      {"coverage_2sigma", cover.coverage_2sigma},
                      {"coverage_2sigma_by_kind", coverageByKind(cover)},
                      {"seconds", seconds}});
  }
  if (options.has("json")) std::printf("%s\n", report.dump(2).c_str());
  return 0;
}

}  // namespace

int runCommand(const std::string& command, const std::vector<std::string>& args) {
  const std::map<std::string, int (*)(const Options&)> commands = {
      {"presets", &listPresets},
      {"demo-project", &demoProjectCommand},
      {"simulate", &simulate},
      {"export", &exportMapCommand},
      {"rtk-align", &rtkAlignCommand},
      {"bench-loops", &benchLoopsCommand},
      {"bench-retrieval", &benchRetrievalCommand},
      {"run", &runPipelineCommand},
      {"ablation", &ablationCommand},
      {"robustness", &robustnessCommand},
      {"bench-cancel", &benchCancelCommand},
      {"eval", &evalCommand},
      {"checkpoints", &checkpointsCommand},
      {"report", &reportCommand},
      {"check", &checkCommand},
      {"prepare", &prepareCommand},
      {"verify-loops", &verifyLoopsCommand},
      {"solve", &solveCommand},
      {"merge-tiles", &mergeTilesCommand},
      {"batch", &batchCommand},
  };
  auto it = commands.find(command);
  if (it == commands.end()) {
    std::fprintf(stderr, "uav-mapfusion-cli: unknown command '%s'\n", command.c_str());
    printUsage(stderr);
    return 2;
  }
  auto options = parseOptions(args);
  if (!options) {
    std::fprintf(stderr, "uav-mapfusion-cli %s: %s\n", command.c_str(), options.error().c_str());
    return 2;
  }
  // The command's own barrier: the error names the command the user ran.
  try {
    return it->second(*options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uav-mapfusion-cli %s: error: %s\n", command.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "uav-mapfusion-cli %s: error (unknown exception)\n", command.c_str());
  }
  return 1;
}

}  // namespace umf::cli
