// bench-cancel: how long a running stage takes to stop after Cancel. Each stage runs on a
// worker thread as the GUI's controller runs it; the main thread cancels at random moments
// inside the stage and times the worker's return.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "cli_support.h"
#include "graph/scene_graph.h"
#include "pipeline/run.h"
#include "pipeline/run_outputs.h"

namespace umf::cli {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

// One stage on a run whose earlier stages are done: a fresh StagedRun each time (a cancelled
// stage leaves its run unusable for a second try), the scene graph reused from `sg`.
struct StageCase {
  pipeline::Stage stage;
  std::function<Expected<void>(pipeline::StagedRun&, ProgressSink&)> run;
};

Expected<void> prepare(pipeline::StagedRun& run, pipeline::Stage stage) {
  if (stage == pipeline::Stage::SceneGraph) return {};
  return run.runUntil(pipeline::previousStage(stage));
}

// Runs `c` once to completion (its duration) and then `trials` times cancelled at a uniform
// random moment within the first 90 % of that duration; the latencies in seconds.
json measureStage(const std::vector<io::Session>& sessions, const pipeline::RunOptions& options,
                  const StageCase& c, int trials, std::mt19937& rng) {
  json row{{"stage", pipeline::stageName(c.stage)}};
  auto fresh = [&]() -> std::unique_ptr<pipeline::StagedRun> {
    auto run = std::make_unique<pipeline::StagedRun>(sessions, options);
    if (auto ok = prepare(*run, c.stage); !ok) {
      row["error"] = ok.error().describe();
      return nullptr;
    }
    return run;
  };
  auto full_run = fresh();
  if (!full_run) return row;
  const auto t0 = Clock::now();
  if (auto ok = c.run(*full_run, nullProgress()); !ok)
    return row["error"] = ok.error().describe(), row;
  const double duration = seconds(Clock::now() - t0);
  row["duration_s"] = duration;
  std::vector<double> latencies;
  int finished_first = 0;
  for (int k = 0; k < trials; ++k) {
    auto run = fresh();
    if (!run) return row;
    std::mutex mutex;
    std::string last_message;  // where the stage was when Cancel came
    ProgressSink sink([&](double, const std::string& message) {
      std::lock_guard lock(mutex);
      last_message = message;
    });
    const double at = std::uniform_real_distribution<double>(0.0, 0.9 * duration)(rng);
    auto started = Clock::now();
    auto worker = std::async(std::launch::async, [&] { return c.run(*run, sink); });
    if (worker.wait_for(std::chrono::duration<double>(at)) == std::future_status::ready) {
      ++finished_first;
      continue;
    }
    const auto cancelled_at = Clock::now();
    sink.cancel();
    const auto result = worker.get();
    const double latency = seconds(Clock::now() - cancelled_at);
    latencies.push_back(latency);
    std::lock_guard lock(mutex);
    std::fprintf(stderr, "  %-11s cancel at %6.2f s (%s): stopped after %.3f s (%s)\n",
                 pipeline::stageName(c.stage), seconds(cancelled_at - started),
                 last_message.c_str(), latency,
                 result ? "ran to its end" : result.error().message.c_str());
  }
  row["latencies_s"] = latencies;
  row["finished_before_cancel"] = finished_first;
  if (!latencies.empty()) {
    std::sort(latencies.begin(), latencies.end());
    row["median_s"] = latencies[latencies.size() / 2];
    row["max_s"] = latencies.back();
  }
  return row;
}

}  // namespace

int benchCancelCommand(const Options& options) {
  const std::string name = options.value("preset").value_or("small");
  const uint32_t seed = uint32_t(options.integerOr("seed", 5));
  const int trials = int(options.integerOr("trials", 10));
  auto folders = presetSessions(name, seed, options.has("quiet"));
  if (!folders) return std::fprintf(stderr, "bench-cancel: %s\n", folders.error().c_str()), 1;
  auto sessions = loadSessions(*folders);
  if (!sessions) return std::fprintf(stderr, "bench-cancel: %s\n", sessions.error().c_str()), 1;
  const std::string out_dir =
      (std::filesystem::temp_directory_path() / "umf-bench-cancel").string();
  // Every stage after the scene graph starts from the same own-frame RTK alignment and scene
  // graph, computed once (the RTK stage then only moves the alignment into the root frame).
  const auto origin = io::defaultProjectOrigin(*sessions);
  if (!origin) return std::fprintf(stderr, "bench-cancel: no RTK fix in any session\n"), 1;
  const rtk::OwnFrameRtk own_rtk =
      rtk::alignOwnFrames(*sessions, *origin, pipeline::RunOptions{}.rtk, nullProgress());
  auto scene_graph = graph::buildSceneGraph(*sessions, {}, {}, nullProgress(), &own_rtk);
  if (!scene_graph)
    return std::fprintf(stderr, "bench-cancel: %s\n", scene_graph.error().describe().c_str()), 1;
  const pipeline::OutputOptions output;
  using S = pipeline::Stage;
  const std::vector<StageCase> cases = {
      {S::SceneGraph, [](auto& r, auto& p) { return r.runSceneGraph(p); }},
      {S::Rtk, [](auto& r, auto& p) { return r.runRtk(p); }},
      {S::Coarse, [](auto& r, auto& p) { return r.runCoarse(p); }},
      {S::Fine, [](auto& r, auto& p) { return r.runFine(p); }},
      {S::Export, [&](auto& r, auto& p) -> Expected<void> {
         auto result = r.result();
         return pipeline::writeRunOutputs(*sessions, result, r.options(), output, out_dir, p);
       }}};
  std::mt19937 rng(seed);
  json table = json::array();
  std::printf("%-12s %10s %8s %10s %8s\n", "stage", "duration_s", "trials", "median_s", "max_s");
  const auto only = options.value("stage");
  for (const auto& c : cases) {
    if (only && *only != pipeline::stageName(c.stage)) continue;
    pipeline::RunOptions run_options;
    if (c.stage != S::SceneGraph)
      run_options.precomputed_scene_graph = &*scene_graph,
      run_options.precomputed_own_rtk = &own_rtk;
    table.push_back(measureStage(*sessions, run_options, c, trials, rng));
    const auto& row = table.back();
    if (row.contains("error")) {
      std::printf("%-12s error: %s\n", pipeline::stageName(c.stage),
                  row["error"].get<std::string>().c_str());
      continue;
    }
    std::printf("%-12s %10.2f %8zu %10.3f %8.3f\n", pipeline::stageName(c.stage),
                row["duration_s"].get<double>(), row["latencies_s"].size(),
                row.value("median_s", 0.0), row.value("max_s", 0.0));
    std::fflush(stdout);
  }
  std::error_code ec;
  std::filesystem::remove_all(out_dir, ec);
  if (const auto file = options.value("out")) std::ofstream(*file) << table.dump(2) << "\n";
  return 0;
}

}  // namespace umf::cli
