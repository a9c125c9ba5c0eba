// run: the whole pipeline headless, writing the outputs docs/session-format.md lists.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "pipeline/parameters.h"
#include "pipeline/project_run.h"
#include "pipeline/report_json.h"
#include "pipeline/run.h"
#include "pipeline/run_outputs.h"
#include "pipeline/workspace.h"
#include "project/project.h"

namespace umf::cli {
namespace {

// Session folders and the user's loop decisions from a project file or the folders given.
struct RunInputs {
  std::vector<io::Session> sessions;
  pipeline::RunOptions options;  ///< the project's parameters, origin and loop decisions
  std::string checkpoints_path;  ///< the project's checkpoints, empty when none
};

tl::expected<RunInputs, std::string> runInputs(const std::vector<std::string>& args) {
  RunInputs in;
  if (args.size() == 1 && std::filesystem::path(args[0]).extension() == ".json") {
    // As the GUI and the batch workflow's steps read it, with the same RTK cache.
    auto project = pipeline::loadProjectRun(args[0]);
    if (!project) return tl::unexpected(project.error().describe());
    for (const auto& w : project->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    in.options = std::move(project->options);
    in.sessions = std::move(project->sessions);
    in.checkpoints_path = project->project.checkpoints_path;
    return in;
  }
  auto sessions = loadSessions(args);
  if (!sessions) return tl::unexpected(sessions.error());
  in.sessions = std::move(*sessions);
  return in;
}

}  // namespace

int runPipelineCommand(const Options& options) {
  const auto out = options.value("out");
  // Usage errors before any work (simulating a preset or importing takes a while).
  std::optional<pipeline::Stage> until_stage;
  if (auto until = options.value("until")) {
    auto stage = pipeline::parseStage(*until);
    if (!stage) {
      std::fprintf(stderr, "run: %s\n", stage.error().message.c_str());
      return 2;
    }
    until_stage = *stage;
  }
  pipeline::RunOptions scratch;
  if (auto set = applySetOption(options, scratch); !set) {
    std::fprintf(stderr, "run: %s\n", set.error().c_str());
    return 2;
  }
  exporter::MapExportOptions formats;  // checked before any work starts
  if (auto ok = applyFormatsOption(options, "las", formats); !ok) {
    std::fprintf(stderr, "run: %s\n", ok.error().c_str());
    return 2;
  }
  std::vector<io::Checkpoint> checkpoints;  // read and validated before any work starts
  if (auto file = options.value("checkpoints")) {
    auto read = io::readCheckpointsCsv(*file);
    if (!read) {
      std::fprintf(stderr, "run: %s\n", read.error().describe().c_str());
      return 1;
    }
    checkpoints = std::move(*read);
  }
  std::vector<std::string> inputs_given = options.positional;
  if (auto preset = options.value("preset")) {
    // A simulator preset: simulated once into the cache folder, then reused.
    const auto seed = uint32_t(options.integerOr("seed", 1));
    auto folders = presetSessions(*preset, seed, options.has("quiet"));
    if (!folders) {
      std::fprintf(stderr, "run: %s\n", folders.error().c_str());
      return 1;
    }
    inputs_given = *folders;
  }
  if (!out || inputs_given.empty()) {
    std::fprintf(stderr,
                 "run: a project file, session folders or --preset NAME, and --out DIR, are "
                 "required\n");
    return 2;
  }
  const bool quiet = options.has("quiet");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = processCpuSeconds();
  auto inputs = runInputs(inputs_given);
  const double import_cpu_s = processCpuSeconds() - cpu0;
  if (!inputs) {
    std::fprintf(stderr, "run: %s\n", inputs.error().c_str());
    return 1;
  }
  const double import_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The command line overrides the project's own settings.
  pipeline::RunOptions ro = inputs->options;
  if (until_stage) ro.until = *until_stage;
  if (auto set = applySetOption(options, ro); !set) {
    std::fprintf(stderr, "run: %s\n", set.error().c_str());
    return 2;
  }
  // --no-rtk and --no-time-alignment are aliases of the registry's rtk.use_rtk and
  // rtk.time_alignment, so they reach report.json's changed parameters like any --set.
  std::string aliases;
  if (options.has("no-rtk")) aliases += "rtk.use_rtk=false,";
  if (options.has("no-time-alignment")) aliases += "rtk.time_alignment=false,";
  if (!aliases.empty()) aliases.pop_back();
  if (auto set = applySetList(aliases, ro); !aliases.empty() && !set) {
    std::fprintf(stderr, "run: %s\n", set.error().c_str());
    return 2;
  }
  ro.nominal_clock_offset_s = options.numberOr("clock-offset", 0);
  auto progress = terminalProgress(quiet);
  auto result = pipeline::runPipeline(inputs->sessions, ro, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!result) {
    std::fprintf(stderr, "run: %s\n", result.error().describe().c_str());
    return 1;
  }
  result->timings_s["import"] = import_s;
  StageTiming import_timing;
  import_timing.name = "import", import_timing.wall_s = import_s;
  import_timing.cpu_s = import_cpu_s;
  import_timing.items = double(inputs->sessions.size()), import_timing.unit = "sessions";
  result->stage_timings.insert(result->stage_timings.begin(), import_timing);
  pipeline::OutputOptions oo;
  oo.write_map = !options.has("no-map");
  oo.map.crs = options.valueOr("crs", "utm") == "enu" ? exporter::CrsChoice::LocalEnu
                                                      : exporter::CrsChoice::Utm;
  oo.map.scan_stride = int(options.integerOr("stride", 1));
  oo.map.write_las = formats.write_las, oo.map.write_ply = formats.write_ply;
  oo.checkpoints_file = options.valueOr("checkpoints", "");
  if (checkpoints.empty() && !inputs->checkpoints_path.empty()) {
    // The project's own checkpoints, unless the command line gave others.
    auto read = io::readCheckpointsCsv(inputs->checkpoints_path);
    if (!read) {
      std::fprintf(stderr, "run: %s\n", read.error().describe().c_str());
      return 1;
    }
    checkpoints = std::move(*read);
    oo.checkpoints_file = inputs->checkpoints_path;
  }
  oo.checkpoints = std::move(checkpoints);
  auto export_progress = terminalProgress(quiet, "export ");
  if (auto ok = pipeline::writeRunOutputs(inputs->sessions, *result, ro, oo, *out, export_progress);
      !ok) {
    std::fprintf(stderr, "\nrun: %s\n", ok.error().describe().c_str());
    return 1;
  }
  if (!quiet) std::fprintf(stderr, "\n");
  if (options.has("json")) {
    std::printf("%s", pipeline::reportJson(inputs->sessions, *result, "", peakRssMb()).c_str());
    return 0;
  }
  size_t accepted = 0;
  for (const auto& l : result->scene_graph.loops) accepted += l.accepted;
  std::printf("%zu sessions, %zu scenes, %zu loops (%zu accepted), stage reached: %s\n",
              inputs->sessions.size(), result->scenes.size(), result->scene_graph.loops.size(),
              accepted, pipeline::stageName(result->reached));
  for (size_t s = 0; s < inputs->sessions.size(); ++s) {
    const auto& a = result->rtk[s];
    if (a.ok)
      std::printf("  %-12s time offset %.4f s (DTW %.4f s), RTK-to-scene RMSE %.3f m\n",
                  inputs->sessions[s].info.name.c_str(), a.offset_s, a.offset_dtw_s,
                  a.residual_rmse_m);
  }
  std::printf("stage times:");
  for (const char* stage : {"import", "scene_graph", "rtk", "coarse", "fine", "export"})
    if (result->timings_s.count(stage)) std::printf(" %s %.1f s,", stage, result->timings_s[stage]);
  std::printf(" peak RSS %.0f MB\n", peakRssMb());
  std::printf("%s", formatTimingTable(result->stage_timings).c_str());
  if (const auto& f = result->checkpoint_figures) {
    std::printf("checkpoints: RMSE_V %.3f m over %zu (mean dz %+.3f m)", f->rmse_v_m, f->count_v,
                f->mean_dz_m);
    if (f->count_h > 0)
      std::printf(", RMSE_H %.3f m over %zu, RMSE_3D %.3f m", f->rmse_h_m, f->count_h,
                  f->rmse_3d_m);
    std::printf(" (ASPRS Edition 2, checkpoint accuracy included)\n");
  }
  for (const auto& w : result->warnings) std::printf("warning: %s\n", w.c_str());
  std::string written = "report.json, poses/";
  if (oo.write_map && oo.map.write_las) written += ", map.las";
  if (oo.write_map && oo.map.write_ply) written += ", map.ply";
  std::printf("outputs in %s (%s)\n", out->c_str(), written.c_str());
  return 0;
}

}  // namespace umf::cli
