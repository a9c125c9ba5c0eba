#include "pipeline/workflow.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "common/input_file.h"
#include "common/json_input.h"
#include "export/las_merge.h"
#include "export/las_tiles.h"
#include "graph/scene_graph_io.h"
#include "io/checkpoints.h"
#include "io/geo.h"
#include "pipeline/rtk_cache.h"
#include "pipeline/run_outputs.h"
#include "pipeline/scene_graph_cache.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace umf::pipeline {
namespace {

bool rtkToAlign(const ProjectRun& run, size_t s) {
  return run.options.use_rtk && run.sessions[s].hasRtk() &&
         runOrigin(run.sessions, run.options).has_value();
}

std::string keyframesKeyOf(const ProjectRun& run, size_t s) {
  return keyframesKey(run.sessions[s], run.options);
}

std::string prepareKey(const ProjectRun& run, size_t s) {
  const auto origin = runOrigin(run.sessions, run.options);
  const std::string what = rtkToAlign(run, s)
                               ? rtkCacheKey(run.sessions[s], *origin, ownFrameConfig(run.options))
                               : "nothing to align";
  return project::hashText("prepare-v2|" + std::to_string(run.sessions[s].info.id) + "|" + what +
                           "|" + keyframesKeyOf(run, s));
}

std::vector<std::string> allKeyframesKeys(const ProjectRun& run) {
  std::vector<std::string> keys;
  for (size_t s = 0; s < run.sessions.size(); ++s) keys.push_back(keyframesKeyOf(run, s));
  return keys;
}

std::string verifyKey(const ProjectRun& run, int part, const WorkflowSettings& w) {
  std::string text = "verify-loops-v2|" + loopSetKey(allKeyframesKeys(run), run.options);
  text += '|';
  text += std::to_string(part);
  text += '/';
  text += std::to_string(w.loop_parts);
  return project::hashText(text);
}

std::string solveKey(const ProjectRun& run, const std::vector<std::string>& verify_keys) {
  // The project file as it is now: its parameters and decisions (read and checked before).
  const auto project_bytes = readWholeFile(run.path, kMaxJsonFileBytes);
  std::string text = "solve-v2|";
  text += project_bytes ? *project_bytes : project_bytes.error().describe();
  for (size_t s = 0; s < run.sessions.size(); ++s) {
    text += '|';
    text += prepareKey(run, s);
  }
  for (const auto& key : verify_keys) {
    text += '|';
    text += key;
  }
  return project::hashText(text);
}

std::string exportKey(const std::string& solve_key, int part, const WorkflowSettings& w) {
  std::ostringstream text;
  text.precision(17);
  text << "export-v1|" << solve_key << "|" << part << "/" << w.export_parts << "|" << w.tile_cell_m
       << "|" << int(w.map.crs) << "|" << w.map.scan_stride << "|" << w.map.min_range_m;
  return project::hashText(text.str());
}

std::string stepsDir(const ProjectRun& run) {
  return run.cache_dir + "/steps";
}

// A folder filled under a temporary name and renamed into place: complete or absent.
struct StagingFolder {
  std::string final_path, path;
  explicit StagingFolder(std::string destination)
      : final_path(std::move(destination)),
        path(final_path + ".tmp-" + std::to_string(::getpid())) {
    std::error_code ec;
    fs::remove_all(path, ec);
    fs::create_directories(path, ec);
  }
  ~StagingFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);  // nothing left when commit() did not happen
  }
  Expected<void> commit() {
    std::error_code ec;
    fs::rename(path, final_path, ec);
    if (ec && fs::exists(final_path))  // another task finished the same step first
      return {};
    if (ec) return fail(ErrorCode::WriteFailed, "cannot move into place: " + ec.message(), path);
    return {};
  }
};

// ---- the solution: what the export steps need of a solved run, at full precision ----

struct Solution {
  io::Geodetic origin;
  bool has_origin = false;
  std::vector<MapGroup> groups;  ///< one map per group (scene)
  std::vector<int> ids;
  std::vector<double> offsets_s;
  std::vector<Trajectory> poses;  ///< per session, per scan, project ENU
};

Solution solutionOf(const RunResult& r, size_t session_count) {
  Solution s;
  s.origin = r.origin, s.has_origin = r.has_origin;
  s.groups = mapGroups(r, session_count);
  for (size_t k = 0; k < session_count; ++k)
    s.offsets_s.push_back(k < r.rtk.size() && r.rtk[k].ok ? r.finalClockOffset(int(k)) : 0.0);
  s.poses = r.poses;
  return s;
}

std::string solutionJson(const Solution& s, const std::vector<io::Session>& sessions) {
  json j = {{"version", 1},
            {"has_origin", s.has_origin},
            {"origin", {s.origin.lat_deg, s.origin.lon_deg, s.origin.alt_m}}};
  for (const auto& g : s.groups)
    j["groups"].push_back({{"sessions", g.sessions}, {"georeferenced", g.georeferenced}});
  for (size_t k = 0; k < s.poses.size(); ++k) {
    json poses = json::array();
    for (const auto& p : s.poses[k]) {
      std::vector<double> row = {p.t_s};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) row.push_back(p.T_world_body.matrix()(r, c));
      poses.push_back(row);
    }
    j["sessions"].push_back(
        {{"id", sessions[k].info.id}, {"offset_s", s.offsets_s[k]}, {"poses", poses}});
  }
  return j.dump();
}

Expected<Solution> readSolution(const std::string& path, const std::vector<io::Session>& sessions) {
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::FileNotFound, "the solve step's solution is missing", path);
  try {
    const json j = json::parse(in);
    Solution s;
    s.has_origin = j.at("has_origin");
    const auto& o = j.at("origin");
    s.origin = {o.at(0).get<double>(), o.at(1).get<double>(), o.at(2).get<double>()};
    for (const auto& g : j.at("groups")) {
      MapGroup group{g.at("sessions").get<std::vector<int>>(), g.at("georeferenced").get<bool>()};
      for (int k : group.sessions)
        if (k < 0 || size_t(k) >= sessions.size())
          return fail(ErrorCode::BadValue, "a scene names session index " + std::to_string(k),
                      path);
      s.groups.push_back(std::move(group));
    }
    const auto& js = j.at("sessions");
    if (js.size() != sessions.size())
      return fail(ErrorCode::BadValue, "the solution is of another set of sessions", path);
    for (size_t k = 0; k < js.size(); ++k) {
      if (js[k].at("id").get<int>() != sessions[k].info.id)
        return fail(ErrorCode::BadValue, "the solution is of another set of sessions", path);
      s.offsets_s.push_back(js[k].at("offset_s").get<double>());
      Trajectory poses;
      for (const auto& row : js[k].at("poses")) {
        if (row.size() != 13) return fail(ErrorCode::BadValue, "a pose is not 13 numbers", path);
        StampedPose p;
        p.t_s = row[0].get<double>();
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 4; ++c)
            p.T_world_body.matrix()(r, c) = row[size_t(1 + 4 * r + c)].get<double>();
        if (!p.T_world_body.matrix().allFinite())
          return fail(ErrorCode::NonFinite, "a pose is not finite", path);
        poses.push_back(p);
      }
      s.poses.push_back(std::move(poses));
    }
    return s;
  } catch (const json::exception& e) {
    return fail(ErrorCode::BadValue, std::string("unreadable solution: ") + e.what(), path);
  }
}

// The delivered map of scene `group` (named as `run` names it) and its part in an export step.
std::string mapName(size_t group, size_t groups) {
  return groups > 1 ? "map_scene" + std::to_string(group) : "map";
}
std::string partName(size_t group) {
  return "map_scene" + std::to_string(group);
}

// ---- the steps ----

// Every session's keyframes, from the prepare steps' files, as buildKeyframes gives them.
Expected<graph::KeyframeSet> readKeyframes(const ProjectRun& run) {
  std::vector<graph::KeyframeSet> per_session;
  for (size_t s = 0; s < run.sessions.size(); ++s) {
    auto set = readSessionKeyframes(keyframesPath(run.cache_dir, keyframesKeyOf(run, s)));
    if (!set) return tl::unexpected(set.error());
    per_session.push_back(std::move(*set));
  }
  return graph::joinKeyframeSets(std::move(per_session));
}

std::vector<std::string> sliceFiles(const std::vector<WorkflowStep>& steps) {
  std::vector<std::string> files;
  for (const auto* step : stepsOf(steps, StepKind::VerifyLoops)) files.push_back(step->output);
  return files;
}

Expected<StepOutcome> prepare(const ProjectRun& run, const WorkflowStep& step,
                              ProgressSink& progress) {
  const size_t s = size_t(step.index);
  const auto& sg = run.options.scene_graph;
  auto keyframe_progress = progress.child(0.0, 0.9);
  auto keyframes =
      graph::buildKeyframes({run.sessions[s]}, sg.keyframes, sg.btc, keyframe_progress);
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "prepare cancelled");
  if (!keyframes) return tl::unexpected(keyframes.error());
  std::error_code ec;
  fs::create_directories(stepsDir(run), ec);
  if (auto ok = writeFileAtomically(keyframesPath(run.cache_dir, keyframesKeyOf(run, s)),
                                    graph::encodeKeyframes(*keyframes));
      !ok)
    return tl::unexpected(ok.error());
  StepOutcome outcome;
  outcome.summary = run.sessions[s].info.name + ": " + std::to_string(keyframes->keyframes.size()) +
                    " keyframes; ";
  json marker = {{"key", step.key},
                 {"session", run.sessions[s].info.id},
                 {"keyframes", keyframes->keyframes.size()}};
  if (rtkToAlign(run, s)) {
    const std::vector<io::Session> one = {run.sessions[s]};
    const auto own = alignOwnFramesCached(one, *runOrigin(run.sessions, run.options),
                                          ownFrameConfig(run.options), run.cache_dir, progress);
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "prepare cancelled");
    const auto& a = own.sessions.front();
    marker["rtk_ok"] = a.ok, marker["offset_s"] = a.offset_s;
    std::ostringstream line;
    line << "own-frame RTK "
         << (a.ok ? "aligned, clock offset " + std::to_string(a.offset_s) + " s"
                  : "not aligned (" + a.message + ")");
    outcome.summary += line.str();
  } else {
    outcome.summary += "no RTK to align";
  }
  if (auto ok = writeFileAtomically(step.output, marker.dump(1) + "\n"); !ok)
    return tl::unexpected(ok.error());
  return outcome;
}

Expected<StepOutcome> verifyLoops(const ProjectRun& run, const WorkflowSettings& settings,
                                  const WorkflowStep& step, ProgressSink& progress) {
  auto keyframes = readKeyframes(run);
  if (!keyframes) return tl::unexpected(keyframes.error());
  const auto& sg = run.options.scene_graph;
  const auto detection =
      graph::detectLoops(*keyframes, sg.btc, sg.loops, progress, {step.index, settings.loop_parts});
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "verify-loops cancelled");
  if (auto ok = writeFileAtomically(step.output, graph::encodeLoops(detection)); !ok)
    return tl::unexpected(ok.error());
  std::ostringstream line;
  line << "slice " << step.index + 1 << "/" << settings.loop_parts << ": "
       << detection.stats.queries << " queries of " << keyframes->keyframes.size() << " keyframes, "
       << detection.stats.candidates << " candidates, " << detection.stats.descriptor_verified
       << " to ICP, " << detection.stats.icp_verified << " verified";
  return StepOutcome{false, line.str()};
}

// The scene graph from the prepare and verify-loops steps' files, as `run` builds it.
Expected<graph::SceneGraphResult> sceneGraphOfSteps(const ProjectRun& run,
                                                    const std::vector<WorkflowStep>& steps,
                                                    const rtk::OwnFrameRtk& own,
                                                    ProgressSink& progress) {
  auto keyframes = readKeyframes(run);
  if (!keyframes) return tl::unexpected(keyframes.error());
  auto loops = readLoopSlices(sliceFiles(steps), keyframes->keyframes.size());
  if (!loops) return tl::unexpected(loops.error());
  // From now on `run` and the GUI find this scene graph in the cache too.
  if (auto ok = recordLoopSet(run.cache_dir, loopSetKey(allKeyframesKeys(run), run.options),
                              sliceFiles(steps));
      !ok)
    return tl::unexpected(ok.error());
  return graph::sceneGraphFrom(run.sessions, std::move(*keyframes), std::move(*loops),
                               sceneGraphConfig(run.options), run.options.loop_overrides, progress,
                               own.computed ? &own : nullptr);
}

Expected<StepOutcome> solve(const ProjectRun& run, const std::vector<WorkflowStep>& steps,
                            const WorkflowStep& step, ProgressSink& progress) {
  // The own-frame RTK alignment the prepare steps left in the cache, then the scene graph of
  // their keyframes and the verified loops.
  rtk::OwnFrameRtk own;
  const auto origin = runOrigin(run.sessions, run.options);
  if (run.options.use_rtk && origin)
    own = alignOwnFramesCached(run.sessions, *origin, ownFrameConfig(run.options), run.cache_dir,
                               progress);
  if (progress.cancelled()) return fail(ErrorCode::Cancelled, "solve cancelled");
  auto graph_progress = progress.child(0.0, 0.2);
  auto scene_graph = sceneGraphOfSteps(run, steps, own, graph_progress);
  if (!scene_graph) return tl::unexpected(scene_graph.error());
  RunOptions options = run.options;
  options.precomputed_scene_graph = &*scene_graph;
  if (own.computed) options.precomputed_own_rtk = &own;
  auto rest = progress.child(0.2, 1.0);
  auto result = runPipeline(run.sessions, options, rest);
  if (!result) return tl::unexpected(result.error());
  OutputOptions output;
  output.write_map = false;  // the export steps write it, part by part
  if (!run.project.checkpoints_path.empty()) {
    auto checkpoints = io::readCheckpointsCsv(run.project.checkpoints_path);
    if (!checkpoints) return tl::unexpected(checkpoints.error());
    output.checkpoints = std::move(*checkpoints);
    output.checkpoints_file = run.project.checkpoints_path;
  }
  StagingFolder folder(step.output);
  if (auto ok = writeRunOutputs(run.sessions, *result, run.options, output, folder.path, progress);
      !ok)
    return tl::unexpected(ok.error());
  const Solution solution = solutionOf(*result, run.sessions.size());
  if (auto ok =
          writeFileAtomically(folder.path + "/solution.json", solutionJson(solution, run.sessions));
      !ok)
    return tl::unexpected(ok.error());
  if (auto ok = folder.commit(); !ok) return tl::unexpected(ok.error());
  return StepOutcome{false, std::to_string(result->scenes.size()) + " scenes solved, " +
                                std::to_string(result->flags.size()) + " flags"};
}

Expected<StepOutcome> exportPart(const ProjectRun& run, const WorkflowSettings& settings,
                                 const std::string& solve_dir, const WorkflowStep& step,
                                 ProgressSink& progress) {
  auto solution = readSolution(solve_dir + "/solution.json", run.sessions);
  if (!solution) return tl::unexpected(solution.error());
  StagingFolder folder(step.output);
  const io::EnuFrame frame(solution->origin);
  uint64_t points = 0;
  for (size_t g = 0; g < solution->groups.size(); ++g) {
    const auto& group = solution->groups[g];
    const auto inputs =
        exporter::mapInputs(run.sessions, solution->poses, solution->offsets_s, group.sessions);
    exporter::MapExportOptions map = settings.map;
    map.write_las = true, map.write_ply = false, map.per_session = false;
    map.tiles = {settings.tile_cell_m, step.index, settings.export_parts};
    if (!group.georeferenced) map.crs = exporter::CrsChoice::LocalEnu;
    auto sub = progress.child(double(g) / double(solution->groups.size()),
                              double(g + 1) / double(solution->groups.size()));
    auto written = exporter::exportMap(inputs, frame, map, folder.path + "/" + partName(g), sub);
    if (!written) return tl::unexpected(written.error());
    points += written->points;
  }
  if (auto ok = folder.commit(); !ok) return tl::unexpected(ok.error());
  return StepOutcome{false, "part " + std::to_string(step.index + 1) + "/" +
                                std::to_string(settings.export_parts) + ": " +
                                std::to_string(points) + " points"};
}

Expected<void> copyFile(const std::string& from, const std::string& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) return fail(ErrorCode::WriteFailed, "cannot copy " + from + ": " + ec.message(), to);
  return {};
}

// One scene's map from its parts: one LAS, or a tile set (a folder of tiles and index.json).
Expected<json> mergeScene(const std::vector<std::string>& parts, const std::string& map_path,
                          double tile_set_m, uint64_t& points) {
  if (tile_set_m > 0.0) {
    const std::string folder = map_path + "_tiles";
    auto set = exporter::writeLasTileSet(parts, folder, tile_set_m);
    if (!set) return tl::unexpected(set.error());
    points += set->points;
    return json{{"tile_set", fs::path(folder).filename().string()},
                {"points", set->points},
                {"tiles", set->tiles.size()},
                {"tile_m", tile_set_m}};
  }
  const std::string map = map_path + ".las";
  auto merged = exporter::mergeLas(parts, map);
  if (!merged) return tl::unexpected(merged.error());
  points += merged->points;
  return json{{"file", fs::path(map).filename().string()},
              {"points", merged->points},
              {"points_per_part", merged->points_per_input}};
}

Expected<StepOutcome> merge(const ProjectRun& run, const WorkflowSettings& settings,
                            const std::vector<WorkflowStep>& steps, const std::string& solve_dir,
                            const WorkflowStep& step, const std::string& out_dir) {
  auto solution = readSolution(solve_dir + "/solution.json", run.sessions);
  if (!solution) return tl::unexpected(solution.error());
  std::error_code ec;
  fs::create_directories(out_dir + "/poses", ec);
  if (ec) return fail(ErrorCode::WriteFailed, "cannot create the output folder", out_dir);
  const auto parts = stepsOf(steps, StepKind::Export);
  json record = {{"key", step.key}, {"maps", json::array()}};
  uint64_t points = 0;
  for (size_t g = 0; g < solution->groups.size(); ++g) {
    std::vector<std::string> inputs;
    for (const auto* part : parts) inputs.push_back(part->output + "/" + partName(g) + ".las");
    auto map = mergeScene(inputs, out_dir + "/" + mapName(g, solution->groups.size()),
                          settings.tile_set_m, points);
    if (!map) return tl::unexpected(map.error());
    record["maps"].push_back(std::move(*map));
  }
  for (const auto& entry : fs::directory_iterator(solve_dir + "/poses", ec))
    if (auto ok =
            copyFile(entry.path().string(), out_dir + "/poses/" + entry.path().filename().string());
        !ok)
      return tl::unexpected(ok.error());
  for (const char* name : {"report.json", "figures.json"})
    if (auto ok = copyFile(solve_dir + "/" + name, out_dir + "/" + name); !ok)
      return tl::unexpected(ok.error());
  // Written last: the merge is done when this names its key.
  if (auto ok = writeFileAtomically(step.output, record.dump(1) + "\n"); !ok)
    return tl::unexpected(ok.error());
  return StepOutcome{false, std::to_string(points) + " points merged from " +
                                std::to_string(parts.size()) + " parts into " + out_dir +
                                (settings.tile_set_m > 0.0 ? " as tile sets" : "")};
}

bool mergeRecorded(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) return false;
  const json j = json::parse(in, nullptr, false);
  return !j.is_discarded() && j.is_object() && j.value("key", "") == key;
}

}  // namespace

const char* stepName(StepKind kind) {
  switch (kind) {
    case StepKind::Prepare:
      return "prepare";
    case StepKind::VerifyLoops:
      return "verify-loops";
    case StepKind::Solve:
      return "solve";
    case StepKind::Export:
      return "export";
    case StepKind::Merge:
      return "merge";
  }
  return "?";
}

std::vector<WorkflowStep> workflowSteps(const ProjectRun& run, const WorkflowSettings& settings,
                                        const std::string& out_dir) {
  std::vector<WorkflowStep> steps;
  std::error_code ec;
  for (size_t s = 0; s < run.sessions.size(); ++s) {
    WorkflowStep step{StepKind::Prepare, int(s), prepareKey(run, s), {}, false};
    step.output = stepsDir(run) + "/prepare-" + step.key + ".json";
    step.done = fs::exists(step.output, ec);
    steps.push_back(step);
  }
  std::vector<std::string> verify_keys;
  for (int p = 0; p < settings.loop_parts; ++p) {
    WorkflowStep slice{StepKind::VerifyLoops, p, verifyKey(run, p, settings), {}, false};
    slice.output = stepsDir(run) + "/loops-" + slice.key + ".bin";
    slice.done = fs::exists(slice.output, ec);
    verify_keys.push_back(slice.key);
    steps.push_back(slice);
  }
  WorkflowStep solved{StepKind::Solve, 0, solveKey(run, verify_keys), {}, false};
  solved.output = run.cache_dir + "/solve-" + solved.key;
  solved.done = fs::exists(solved.output + "/solution.json", ec);
  steps.push_back(solved);
  std::string merge_text = "merge-v2|" + std::to_string(settings.tile_set_m);
  for (int p = 0; p < settings.export_parts; ++p) {
    WorkflowStep part{StepKind::Export, p, exportKey(solved.key, p, settings), {}, false};
    part.output = run.cache_dir + "/export-" + part.key;
    part.done = fs::is_directory(part.output, ec);
    merge_text += '|';
    merge_text += part.key;
    steps.push_back(part);
  }
  WorkflowStep merged{StepKind::Merge, 0, project::hashText(merge_text), {}, false};
  merged.output = out_dir + "/workflow.json";
  merged.done = mergeRecorded(merged.output, merged.key);
  steps.push_back(merged);
  return steps;
}

std::vector<const WorkflowStep*> stepsOf(const std::vector<WorkflowStep>& steps, StepKind kind) {
  std::vector<const WorkflowStep*> of;
  for (const auto& s : steps)
    if (s.kind == kind) of.push_back(&s);
  return of;
}

Expected<StepOutcome> runWorkflowStep(const ProjectRun& run, const WorkflowSettings& settings,
                                      const std::string& out_dir, const WorkflowStep& step,
                                      ProgressSink& progress) {
  // The step as the workflow sees it now: done since it was listed, or its inputs missing.
  const auto steps = workflowSteps(run, settings, out_dir);
  const WorkflowStep* now = nullptr;
  for (const auto& s : steps)
    if (s.kind == step.kind && s.index == step.index) now = &s;
  if (!now || now->key != step.key)
    return fail(ErrorCode::InvalidArgument,
                std::string(stepName(step.kind)) + " step is not one of this workflow's");
  if (now->done)
    return StepOutcome{true, std::string(stepName(step.kind)) + " " + std::to_string(step.index) +
                                 ": in the cache"};
  auto require = [&](StepKind kind) -> Expected<void> {
    for (const auto* s : stepsOf(steps, kind))
      if (!s->done)
        return fail(ErrorCode::InvalidArgument,
                    std::string(stepName(kind)) + " step " + std::to_string(s->index) +
                        " has not run (its output " + s->output + " is missing)");
    return {};
  };
  const std::string solve_dir = stepsOf(steps, StepKind::Solve).front()->output;
  switch (step.kind) {
    case StepKind::Prepare:
      return prepare(run, *now, progress);
    case StepKind::VerifyLoops:
      if (auto ok = require(StepKind::Prepare); !ok) return tl::unexpected(ok.error());
      return verifyLoops(run, settings, *now, progress);
    case StepKind::Solve:
      if (auto ok = require(StepKind::VerifyLoops); !ok) return tl::unexpected(ok.error());
      return solve(run, steps, *now, progress);
    case StepKind::Export:
      if (auto ok = require(StepKind::Solve); !ok) return tl::unexpected(ok.error());
      return exportPart(run, settings, solve_dir, *now, progress);
    case StepKind::Merge:
      if (auto ok = require(StepKind::Export); !ok) return tl::unexpected(ok.error());
      return merge(run, settings, steps, solve_dir, *now, out_dir);
  }
  return fail(ErrorCode::InvalidArgument, "unknown step");
}

}  // namespace umf::pipeline
