#include "pipeline/run_outputs.h"

#include <chrono>
#include <filesystem>

#include "common/atomic_file.h"
#include "eval/checkpoint_eval.h"
#include "io/tum.h"
#include "pipeline/figures_json.h"
#include "pipeline/overlap_check.h"
#include "pipeline/report_json.h"

namespace umf::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

// The final map against the surveyed checkpoints: report.json's section, and a flag when there
// are too few for an accuracy statement or the map misses some.
Expected<eval::CheckpointReport> checkMapAgainstCheckpoints(
    const std::vector<io::Session>& sessions, RunResult& r, const OutputOptions& output,
    ProgressSink& progress) {
  const auto t0 = Clock::now();
  std::erase_if(r.flags, [](const Flag& f) { return f.code.rfind("checkpoints_", 0) == 0; });
  eval::CheckpointConfig config;
  auto report = eval::evaluateCheckpoints(sessions, r.poses, output.checkpoints,
                                          io::EnuFrame(r.origin), config, progress);
  if (!report) return tl::unexpected(report.error());
  r.checkpoint_figures = report->figures;
  for (const auto& w : report->warnings) {
    r.warnings.push_back(w.message);
    r.flags.push_back({w.code, -1, -1, w.figure, "checkpoints", w.message, Stage::Export});
  }
  recordTimings(r, {threadSummed("export/checkpoints", secondsSince(t0),
                                 double(output.checkpoints.size()), "checkpoints")});
  return report;
}

}  // namespace

std::vector<MapGroup> mapGroups(const RunResult& r, size_t session_count) {
  std::vector<MapGroup> groups;
  if (r.scenes.empty()) {
    groups.push_back({{}, r.has_origin});
    for (size_t s = 0; s < session_count; ++s) groups.back().sessions.push_back(int(s));
  }
  for (const auto& scene : r.scenes)
    groups.push_back({scene.sessions, scene.georeferenced && r.has_origin});
  return groups;
}

Expected<void> writeRunOutputs(const std::vector<io::Session>& sessions, RunResult& r,
                               const RunOptions& options, const OutputOptions& output,
                               const std::string& out_dir, ProgressSink& progress) {
  const auto t0 = Clock::now();
  const StageClock clock;
  exporter::MapExportResult parts;  // the time of every map's parts, summed
  std::error_code ec;
  std::filesystem::create_directories(out_dir + "/poses", ec);
  if (ec)
    return fail(ErrorCode::WriteFailed, "cannot create the output folder: " + ec.message(),
                out_dir);
  const io::EnuFrame frame(r.origin);
  for (size_t s = 0; s < sessions.size(); ++s)
    if (auto ok = io::writeTum(
            out_dir + "/poses/" + io::safeFileName(sessions[s].info.name) + ".txt", r.poses[s]);
        !ok)
      return tl::unexpected(ok.error());
  std::string crs = "local ENU";
  if (output.write_map) {
    const std::vector<MapGroup> groups = mapGroups(r, sessions.size());
    std::vector<double> offsets;  // the RTK clock offsets give the LAS its GPS time
    for (size_t s = 0; s < r.rtk.size(); ++s)
      offsets.push_back(r.rtk[s].ok ? r.finalClockOffset(int(s)) : 0.0);
    for (size_t g = 0; g < groups.size(); ++g) {
      const auto inputs = exporter::mapInputs(sessions, r.poses, offsets, groups[g].sessions);
      exporter::MapExportOptions mo = output.map;
      if (!groups[g].georeferenced) mo.crs = exporter::CrsChoice::LocalEnu;
      const std::string stem =
          out_dir + (groups.size() > 1 ? "/map_scene" + std::to_string(g) : "/map");
      auto sub =
          progress.child(double(g) / double(groups.size()), double(g + 1) / double(groups.size()));
      auto result = exporter::exportMap(inputs, frame, mo, stem, sub);
      if (!result) return tl::unexpected(result.error());
      if (g == 0) crs = result->crs_name;
      parts.points += result->points;
      parts.read_s += result->read_s, parts.place_s += result->place_s;
      parts.las_s += result->las_s, parts.ply_s += result->ply_s;
      if (result->points_dropped)
        r.warnings.push_back(stem + ": " + std::to_string(result->points_dropped) +
                             " points could not be projected to " + result->crs_name +
                             " or stored in the LAS coordinates, dropped");
      r.warnings.insert(r.warnings.end(), result->time_warnings.begin(),
                        result->time_warnings.end());
    }
  }
  r.timings_s["export"] = secondsSince(t0);
  const double points = double(parts.points);
  recordTimings(r, {clock.stop("export", points, "points"),
                    threadSummed("export/read_scans", parts.read_s, points, "points"),
                    threadSummed("export/place_points", parts.place_s, points, "points")});
  if (output.write_map && output.map.write_las)
    recordTimings(r, {threadSummed("export/las", parts.las_s, points, "points")});
  if (output.write_map && output.map.write_ply)
    recordTimings(r, {threadSummed("export/ply", parts.ply_s, points, "points")});
  std::vector<eval::PairOverlap> pairs;
  if (output.check_overlap && r.reached >= Stage::SceneGraph) {
    // The delivered map's own check: where sessions overlap, do their surfaces agree?
    const auto t1 = Clock::now();
    std::erase_if(r.flags, [](const Flag& f) { return f.stage == Stage::Export; });
    OverlapCheckConfig check;
    check.max_dz_p95_m = options.overlap_warning_m;
    pairs = runOverlapQa(sessions, r);
    for (auto& f : overlapFlags(sessions, r, pairs, check, Stage::Export)) {
      r.warnings.push_back(f.message);
      r.flags.push_back(std::move(f));
    }
    r.timings_s["overlap_check"] = secondsSince(t1);
    recordTimings(
        r, {threadSummed("export/overlap_check", secondsSince(t1), double(pairs.size()), "pairs")});
  }
  std::optional<eval::CheckpointReport> checkpoints;
  if (!output.checkpoints.empty() && r.has_origin) {
    auto report = checkMapAgainstCheckpoints(sessions, r, output, progress);
    if (!report) return tl::unexpected(report.error());
    checkpoints = std::move(*report);
  }
  ReportExtras extras;
  extras.crs = crs;
  extras.overlap = &pairs;
  extras.checkpoints = checkpoints ? &*checkpoints : nullptr;
  extras.checkpoints_file = output.checkpoints_file;
  if (auto written = writeFileAtomically(out_dir + "/report.json",
                                         fullReportJson(sessions, r, options, extras) + "\n");
      !written)
    return written;
  return writeFileAtomically(out_dir + "/figures.json",
                             reportFiguresJson(sessions, r, pairs) + "\n");
}

}  // namespace umf::pipeline
