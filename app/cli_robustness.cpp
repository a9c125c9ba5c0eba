// robustness: the randomized proving ground (surveys unlike the presets, judged by their worst
// case) and, with --faults, one session of a preset made wrong on purpose. The judgement is
// core/pipeline/proving_ground; here: the draws, the simulation cache, printing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "pipeline/proving_ground.h"
#include "sim/random_survey.h"
#include "sim/survey.h"

namespace umf::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path cacheRoot() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  return (xdg ? fs::path(xdg) : fs::path(home ? home : "/tmp") / ".cache") / "uav-mapfusion";
}

// Simulates the survey into `dir` unless a complete copy is there already; the error, or "".
std::string simulateOnce(const sim::RandomSurvey& draw, const fs::path& dir, bool quiet) {
  if (fs::exists(dir / "complete")) return {};
  fs::remove_all(dir);
  sim::SurveyOptions options;
  options.seed = 1, options.sessions = draw.sessions;
  auto progress = terminalProgress(quiet, "simulate " + draw.preset.name + " ");
  auto r = sim::simulateSurvey(draw.preset, options, dir.string(), progress);
  if (!r) return r.error().describe();
  std::ofstream(dir / "complete") << "simulated\n";
  return {};
}

void printSurvey(const json& row) {
  if (row.contains("error")) {
    std::printf("%-16s error: %s\n", row["survey"].get<std::string>().c_str(),
                row["error"].get<std::string>().c_str());
    return;
  }
  double worst_offset = 0.0;
  for (const auto& s : row["sessions"])
    if (s["offset_error_ms"].is_number())
      worst_offset = std::max(worst_offset, s["offset_error_ms"].get<double>());
  std::printf(
      "%-16s %2zu sess  ATE %7.3f m (raw %7.3f, rtk-only %7.3f)  AWD/floor %5.2f  "
      "worst offset %8.1f ms  pairs %zu/%zu  %s\n",
      row["survey"].get<std::string>().c_str(), row["sessions"].size(), row["ate_m"].get<double>(),
      row["ate_raw_m"].get<double>(), row["ate_rtk_only_m"].get<double>(),
      row["awd_ratio"].get<double>(), worst_offset, row["connected_pairs"].get<size_t>(),
      row["overlapping_pairs"].get<size_t>(), row["flagged"].get<bool>() ? "FLAGGED" : "");
}

void printSummary(const json& s) {
  std::printf("\n%-28s %6s %10s %10s %10s\n", "metric", "n", "worst", "p95", "median");
  for (const char* key :
       {"offset_error_ms", "offset_error_unflagged_ms", "rtk_fit_m", "session_ate_m",
        "session_ate_unflagged_m", "session_ate_rtk_ok_m", "awd_ratio_unflagged"}) {
    const auto& m = s[key];
    if (m["n"].get<size_t>() == 0) continue;
    std::printf("%-28s %6zu %10.4f %10.4f %10.4f\n", key, m["n"].get<size_t>(),
                m["worst"].get<double>(), m["p95"].get<double>(), m["median"].get<double>());
  }
  for (const char* key :
       {"unflagged_sessions_ate_over_0.2m", "unflagged_surveys_awd_over_1.5",
        "unflagged_surveys_worse_than_raw_and_rtk_only", "overlapping_pairs", "connected_pairs",
        "overlapping_pairs_relief_le_10m", "connected_pairs_relief_le_10m"})
    std::printf("%-46s %zu\n", key, s[key].get<size_t>());
}

// One session of the preset made wrong: its clock offset off by seconds, or its RTK biased.
int faultsCommand(const Options& options) {
  const std::string name = options.value("preset").value_or("small");
  const uint32_t seed = uint32_t(options.integerOr("seed", 5));
  const bool quiet = options.has("quiet");
  auto folders = presetSessions(name, seed, quiet);
  if (!folders) return std::fprintf(stderr, "robustness: %s\n", folders.error().c_str()), 1;
  auto sessions = loadSessions(*folders);
  if (!sessions) return std::fprintf(stderr, "robustness: %s\n", sessions.error().c_str()), 1;
  const int faulty = sessions->size() > 1 ? 1 : 0;
  auto table = pipeline::injectedFaultTable(*sessions, faulty);
  if (!table) return std::fprintf(stderr, "robustness: %s\n", table.error().describe().c_str()), 1;
  std::printf("%-14s %-10s %-13s %-s\n", "fault", "faulty_ate", "faulty_status",
              "other sessions' ATE (m) / clean");
  for (const auto& row : *table) {
    std::string others;
    const auto& ates = row["ate_m"];
    for (size_t s = 0; s < ates.size(); ++s)
      if (int(s) != faulty) {
        char cell[48];
        std::snprintf(cell, sizeof cell, "%.3f/%.3f ", ates[s].get<double>(),
                      row["clean_ate_m"][s].get<double>());
        others += cell;
      }
    std::printf("%-14s %10.3f %-13s %s(worst ×%.2f)\n", row["fault"].get<std::string>().c_str(),
                row["faulty_ate_m"].get<double>(), row["faulty_status"].get<std::string>().c_str(),
                others.c_str(), row["others_worst_ratio"].get<double>());
  }
  if (const auto file = options.value("out")) std::ofstream(*file) << table->dump(2) << "\n";
  return 0;
}

// The survey simulated (once) and judged; the row carries the draw's name and description.
json judgeSurvey(const sim::RandomSurvey& draw, const fs::path& dir, bool quiet) {
  json row{{"survey", draw.preset.name}, {"description", draw.description}};
  if (auto error = simulateOnce(draw, dir, quiet); !error.empty()) return row["error"] = error, row;
  std::vector<std::string> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) folders.push_back(e.path().string());
  std::sort(folders.begin(), folders.end());
  auto sessions = loadSessions(folders);
  if (!sessions) return row["error"] = sessions.error(), row;
  auto progress = terminalProgress(quiet, draw.preset.name + " ");
  row.update(pipeline::evaluateSurvey(*sessions, draw.preset.scene.relief_m, progress));
  if (!quiet) std::fprintf(stderr, "\n");
  return row;
}

}  // namespace

int robustnessCommand(const Options& options) {
  if (options.has("faults")) return faultsCommand(options);
  const int count = int(options.integerOr("count", 40));
  const uint32_t seed = uint32_t(options.integerOr("seed", 1));
  const int first = int(options.integerOr("first", 0));
  const bool quiet = options.has("quiet");
  if (count < 1 || count > 10000)
    return std::fprintf(stderr, "robustness: --count must be 1..10000\n"), 2;
  json surveys = json::array();
  const auto out_file = options.value("out");
  for (int i = first; i < first + count; ++i) {
    const auto draw = sim::drawRandomSurvey(seed, i);
    if (!quiet)
      std::fprintf(stderr, "%s: %s\n", draw.preset.name.c_str(), draw.description.c_str());
    const fs::path dir = cacheRoot() / "robustness" / draw.preset.name;
    if (options.has("simulate-only")) {
      if (auto error = simulateOnce(draw, dir, quiet); !error.empty())
        std::fprintf(stderr, "%s: %s\n", draw.preset.name.c_str(), error.c_str());
      continue;
    }
    surveys.push_back(judgeSurvey(draw, dir, quiet));
    printSurvey(surveys.back());
    std::fflush(stdout);
    if (out_file)  // written after every survey: a long run can be read while it goes on
      std::ofstream(*out_file) << json{{"seed", seed},
                                       {"first", first},
                                       {"surveys", surveys},
                                       {"summary", pipeline::summariseSurveys(surveys)}}
                                      .dump(2)
                               << "\n";
  }
  if (options.has("simulate-only")) return 0;
  const auto s = pipeline::summariseSurveys(surveys);
  printSummary(s);
  return 0;
}

}  // namespace umf::cli
