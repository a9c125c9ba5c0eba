// robustness: the randomized proving ground (surveys unlike the presets, judged by their worst
// case) and, with --faults, one session of a preset made wrong on purpose.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "cli_support.h"
#include "eval/ground_truth.h"
#include "eval/loop_eval.h"
#include "eval/map_assembly.h"
#include "eval/map_eval.h"
#include "eval/trajectory_eval.h"
#include "pipeline/overlap_check.h"
#include "pipeline/report_json.h"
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

double ate(const Trajectory& poses, const Trajectory& truth) {
  return eval::trajectoryError({poses}, {truth}).ate_m;
}

// Worst, 95th percentile and median of a list (NaN when empty).
json summary(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return {{"n", 0}};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
  };
  return {{"n", v.size()}, {"worst", v.back()}, {"p95", at(0.95)}, {"median", at(0.5)}};
}

// Each session's odometry fitted to its own RTK alone: the naive georeference.
std::vector<Trajectory> rtkOnly(const std::vector<io::Session>& sessions, const io::EnuFrame& f) {
  std::vector<Trajectory> out;
  for (const auto& s : sessions) {
    const auto a = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, f);
    Trajectory t = s.poses;
    if (a.ok)
      for (auto& p : t) p.T_world_body = a.T_root_enu.inverse() * p.T_world_body;
    out.push_back(std::move(t));
  }
  return out;
}

// Session pairs whose footprints overlap by at least `share` of the smaller one: 20 m ground
// cells within ±40 m of the true track (what a nadir scanner at survey height covers).
std::vector<std::pair<int, int>> overlappingPairs(const std::vector<Trajectory>& truth,
                                                  double share) {
  std::vector<std::set<std::pair<int, int>>> cells(truth.size());
  for (size_t s = 0; s < truth.size(); ++s)
    for (const auto& p : truth[s]) {
      const auto t = p.T_world_body.translation();
      for (int dx = -2; dx <= 2; ++dx)
        for (int dy = -2; dy <= 2; ++dy)
          cells[s].insert({int(std::floor(t.x() / 20.0)) + dx, int(std::floor(t.y() / 20.0)) + dy});
    }
  std::vector<std::pair<int, int>> out;
  for (size_t a = 0; a < truth.size(); ++a)
    for (size_t b = a + 1; b < truth.size(); ++b) {
      size_t common = 0;
      for (const auto& c : cells[a]) common += cells[b].count(c);
      if (double(common) >= share * double(std::min(cells[a].size(), cells[b].size())))
        out.push_back({int(a), int(b)});
    }
  return out;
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

// Session s's worst unheld stretch: the error the run predicted there and the largest it really
// has there against the truth (null without such a stretch) — the check's calibration.
json unheldCalibration(const pipeline::RunResult& run, size_t s, const Trajectory& truth) {
  json out{{"unheld_predicted_m", nullptr}, {"unheld_actual_max_m", nullptr}};
  if (s >= run.unheld_spans.size() || run.unheld_spans[s].empty()) return out;
  const auto& spans = run.unheld_spans[s];
  const auto worst = *std::max_element(spans.begin(), spans.end(), [](auto& a, auto& b) {
    return a.predicted_error_m < b.predicted_error_m;
  });
  out["unheld_predicted_m"] = worst.predicted_error_m;
  out["unheld_length_m"] = worst.length_m;
  const auto& poses = run.poses[s];
  if (poses.size() != truth.size()) return out;
  double actual = 0.0;
  for (size_t i = worst.first; i <= worst.last && i < poses.size(); ++i)
    actual = std::max(
        actual, (poses[i].T_world_body.translation() - truth[i].T_world_body.translation()).norm());
  out["unheld_actual_max_m"] = actual;
  return out;
}

json evaluateSurvey(const sim::RandomSurvey& draw, const fs::path& dir, bool quiet) {
  json row{{"survey", draw.preset.name}, {"description", draw.description}};
  if (auto error = simulateOnce(draw, dir, quiet); !error.empty()) return row["error"] = error, row;
  std::vector<std::string> folders;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) folders.push_back(e.path().string());
  std::sort(folders.begin(), folders.end());
  auto sessions = loadSessions(folders);
  if (!sessions) return row["error"] = sessions.error(), row;
  auto progress = terminalProgress(quiet, draw.preset.name + " ");
  const auto t0 = std::chrono::steady_clock::now();
  auto run = pipeline::runPipeline(*sessions, {}, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!run) return row["error"] = run.error().describe(), row;
  // The delivered run's own overlap check, as `run` makes it at export: a pair whose surfaces
  // disagree, or that overlaps widely with no loop between them, is a flag the user sees.
  const auto overlap = pipeline::runOverlapQa(*sessions, *run);
  for (auto& f : pipeline::overlapFlags(*sessions, *run, overlap, {}, pipeline::Stage::Export))
    run->flags.push_back(std::move(f));
  row["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const io::EnuFrame project(run->origin);
  auto truth = eval::readSurveyTruth(*sessions, project);
  if (!truth) return row["error"] = truth.error().describe(), row;
  const auto naive = rtkOnly(*sessions, project);
  row["sessions"] = json::array();
  bool any_flag = !run->flags.empty();
  for (size_t s = 0; s < sessions->size(); ++s) {
    const auto gt = eval::readGroundTruth((*sessions)[s].folder);
    const auto& a = run->rtk[s];
    json codes = json::array();
    for (const auto* f : run->flagsOf(int(s))) codes.push_back(f->code);
    row["sessions"].push_back(
        {{"name", (*sessions)[s].info.name},
         {"offset_error_ms",
          a.ok && gt ? 1000 * std::abs(a.offset_s - gt->rtk_time_offset_s) : std::nan("")},
         {"rtk_fit_m", a.ok ? a.check.fixed_rmse_m : std::nan("")},
         {"rtk_to_scene_rmse_m", a.ok ? a.residual_rmse_m : std::nan("")},
         {"status", pipeline::rtkStatus(*run, int(s))},
         {"flags", codes},
         {"flagged", !codes.empty()},
         {"ate_m", ate(run->poses[s], truth->poses[s])},
         {"ate_raw_m", ate(run->initial_poses[s], truth->poses[s])},
         {"ate_rtk_only_m", ate(naive[s], truth->poses[s])}});
    row["sessions"].back().update(unheldCalibration(*run, s, truth->poses[s]));
  }
  const auto e = eval::trajectoryError(run->poses, truth->poses);
  const auto e_raw = eval::trajectoryError(run->initial_poses, truth->poses);
  const auto e_rtk = eval::trajectoryError(naive, truth->poses);
  auto cache = eval::loadScanCache(*sessions, 2);
  if (!cache) return row["error"] = cache.error().describe(), row;
  const auto awd = [&](const std::vector<Trajectory>& poses) {
    return eval::evaluateMap(eval::assembleMap(*cache, poses, Eigen::Isometry3d::Identity(), 0.2),
                             truth->reference)
        .awd_m;
  };
  const double awd_full = awd(run->poses), awd_floor = awd(truth->poses);
  // Connectivity: every pair whose footprints overlap by ≥ 20 % in one scene.
  const auto pairs = overlappingPairs(truth->poses, 0.2);
  size_t connected = 0;
  for (const auto& [a, b] : pairs)
    connected += run->scene_graph.graph.scene_of_session[size_t(a)] ==
                 run->scene_graph.graph.scene_of_session[size_t(b)];
  row["ate_m"] = e.ate_m, row["ate_raw_m"] = e_raw.ate_m, row["ate_rtk_only_m"] = e_rtk.ate_m;
  row["awd_m"] = awd_full, row["awd_floor_m"] = awd_floor, row["awd_ratio"] = awd_full / awd_floor;
  row["overlapping_pairs"] = pairs.size(), row["connected_pairs"] = connected;
  row["flagged"] = any_flag;
  row["relief_m"] = draw.preset.scene.relief_m;
  row["worse_than_baselines"] = e.ate_m > e_raw.ate_m && e.ate_m > e_rtk.ate_m;
  row["flags"] = json::array();
  for (const auto& f : run->flags) row["flags"].push_back(f.code + ": " + f.message);
  return row;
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

// The table the issue asks for: worst / p95 / median of each metric, and the target counts.
json summarise(const json& surveys) {
  std::vector<double> offset, offset_unflagged, ate_session, ate_unflagged, ate_fixed, awd, fit;
  size_t unflagged_over = 0, worse_unflagged = 0, pairs = 0, connected = 0, flat_pairs = 0,
         flat_connected = 0, awd_over = 0, surveys_ok = 0;
  for (const auto& row : surveys) {
    if (row.contains("error")) continue;
    ++surveys_ok;
    const bool survey_flagged = row["flagged"].get<bool>();
    for (const auto& s : row["sessions"]) {
      const bool flagged = s["flagged"].get<bool>() || survey_flagged;
      if (s["offset_error_ms"].is_number()) {
        offset.push_back(s["offset_error_ms"]);
        if (!flagged) offset_unflagged.push_back(s["offset_error_ms"]);
      }
      if (s["rtk_fit_m"].is_number()) fit.push_back(s["rtk_fit_m"]);
      ate_session.push_back(s["ate_m"]);
      if (!flagged) {
        ate_unflagged.push_back(s["ate_m"]);
        if (s["status"] == "ok") ate_fixed.push_back(s["ate_m"]);
        unflagged_over += s["ate_m"].get<double>() > 0.2;
      }
    }
    if (!survey_flagged) {
      awd.push_back(row["awd_ratio"]);
      awd_over += row["awd_ratio"].get<double>() > 1.5;
      worse_unflagged += row["worse_than_baselines"].get<bool>();
    }
    pairs += row["overlapping_pairs"].get<size_t>();
    connected += row["connected_pairs"].get<size_t>();
    if (row["relief_m"].get<double>() <= 10.0)
      flat_pairs += row["overlapping_pairs"].get<size_t>(),
          flat_connected += row["connected_pairs"].get<size_t>();
  }
  return {{"surveys", surveys_ok},
          {"offset_error_ms", summary(offset)},
          {"offset_error_unflagged_ms", summary(offset_unflagged)},
          {"rtk_fit_m", summary(fit)},
          {"session_ate_m", summary(ate_session)},
          {"session_ate_unflagged_m", summary(ate_unflagged)},
          {"session_ate_rtk_ok_m", summary(ate_fixed)},
          {"awd_ratio_unflagged", summary(awd)},
          {"unflagged_sessions_ate_over_0.2m", unflagged_over},
          {"unflagged_surveys_awd_over_1.5", awd_over},
          {"unflagged_surveys_worse_than_raw_and_rtk_only", worse_unflagged},
          {"overlapping_pairs", pairs},
          {"connected_pairs", connected},
          {"overlapping_pairs_relief_le_10m", flat_pairs},
          {"connected_pairs_relief_le_10m", flat_connected}};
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
  auto sg = graph::buildSceneGraph(*sessions);
  if (!sg) return std::fprintf(stderr, "robustness: %s\n", sg.error().describe().c_str()), 1;
  const int faulty = sessions->size() > 1 ? 1 : 0;
  struct Case {
    std::string label;
    double clock_s, bias_m;
  };
  const std::vector<Case> cases = {{"clean", 0, 0},          {"clock +0.5 s", 0.5, 0},
                                   {"clock +1 s", 1.0, 0},   {"clock +3 s", 3.0, 0},
                                   {"clock +10 s", 10.0, 0}, {"bias 1 m", 0, 1.0},
                                   {"bias 5 m", 0, 5.0},     {"bias 20 m", 0, 20.0}};
  json out = json::array();
  std::vector<double> clean;
  std::printf("%-14s %-10s %-13s %-s\n", "fault", "faulty_ate", "faulty_status",
              "other sessions' ATE (m) / clean");
  for (const auto& c : cases) {
    auto corrupted = *sessions;
    if (c.bias_m > 0) {
      auto& rtk = corrupted[size_t(faulty)].rtk;
      const io::EnuFrame frame(rtk.front().position);
      for (auto& x : rtk)
        x.position = frame.toGeodetic(frame.toEnu(x.position) +
                                      Eigen::Vector3d(0.8 * c.bias_m, 0.6 * c.bias_m, 0));
    }
    // The clean scene graph without its own-frame RTK: the RTK stage aligns the corrupted RTK.
    pipeline::RunOptions run_options;
    run_options.precomputed_scene_graph = &*sg;
    run_options.until = pipeline::Stage::Coarse;
    if (c.clock_s > 0) run_options.injected_clock_error_s[faulty] = c.clock_s;
    auto run = pipeline::runPipeline(corrupted, run_options);
    if (!run) return std::fprintf(stderr, "robustness: %s\n", run.error().describe().c_str()), 1;
    auto truth = eval::readSurveyTruth(*sessions, io::EnuFrame(run->origin));
    if (!truth)
      return std::fprintf(stderr, "robustness: %s\n", truth.error().describe().c_str()), 1;
    std::vector<double> ates;
    for (size_t s = 0; s < sessions->size(); ++s)
      ates.push_back(ate(run->coarse_poses[s], truth->poses[s]));
    if (clean.empty()) clean = ates;
    double worst_ratio = 0.0;
    std::string others;
    for (size_t s = 0; s < ates.size(); ++s)
      if (int(s) != faulty) {
        worst_ratio = std::max(worst_ratio, ates[s] / clean[s]);
        char cell[48];
        std::snprintf(cell, sizeof cell, "%.3f/%.3f ", ates[s], clean[s]);
        others += cell;
      }
    const std::string status = pipeline::rtkStatus(*run, faulty);
    std::printf("%-14s %10.3f %-13s %s(worst ×%.2f)\n", c.label.c_str(), ates[size_t(faulty)],
                status.c_str(), others.c_str(), worst_ratio);
    json flags = json::array();
    for (const auto& f : run->flags) flags.push_back(f.code + ": " + f.message);
    out.push_back({{"fault", c.label},
                   {"faulty_session", (*sessions)[size_t(faulty)].info.name},
                   {"faulty_ate_m", ates[size_t(faulty)]},
                   {"faulty_status", status},
                   {"ate_m", ates},
                   {"clean_ate_m", clean},
                   {"others_worst_ratio", worst_ratio},
                   {"flags", flags}});
  }
  if (const auto file = options.value("out")) std::ofstream(*file) << out.dump(2) << "\n";
  return 0;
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
    surveys.push_back(evaluateSurvey(draw, dir, quiet));
    printSurvey(surveys.back());
    std::fflush(stdout);
    if (out_file)  // written after every survey: a long run can be read while it goes on
      std::ofstream(*out_file) << json{{"seed", seed},
                                       {"first", first},
                                       {"surveys", surveys},
                                       {"summary", summarise(surveys)}}
                                      .dump(2)
                               << "\n";
  }
  if (options.has("simulate-only")) return 0;
  const auto s = summarise(surveys);
  printSummary(s);
  return 0;
}

}  // namespace umf::cli
