#include "pipeline/proving_ground.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "eval/baselines.h"
#include "eval/ground_truth.h"
#include "eval/map_assembly.h"
#include "eval/map_eval.h"
#include "eval/trajectory_eval.h"
#include "graph/scene_graph.h"
#include "pipeline/overlap_check.h"
#include "pipeline/report_json.h"
#include "pipeline/run.h"

namespace umf::pipeline {
namespace {

using nlohmann::json;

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

// Session s's worst unheld stretch: the error the run predicted there and the largest it really
// has there against the truth (null without such a stretch) — the check's calibration.
json unheldCalibration(const RunResult& run, size_t s, const Trajectory& truth) {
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

}  // namespace

json evaluateSurvey(const std::vector<io::Session>& sessions, double relief_m,
                    ProgressSink& progress) {
  json row = json::object();
  const auto t0 = std::chrono::steady_clock::now();
  auto run = runPipeline(sessions, {}, progress);
  if (!run) return row["error"] = run.error().describe(), row;
  // The delivered run's own overlap check, as `run` makes it at export: a pair whose surfaces
  // disagree, or that overlaps widely with no loop between them, is a flag the user sees.
  const auto overlap = runOverlapQa(sessions, *run);
  for (auto& f : overlapFlags(sessions, *run, overlap, {}, Stage::Export))
    run->flags.push_back(std::move(f));
  row["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const io::EnuFrame project(run->origin);
  auto truth = eval::readSurveyTruth(sessions, project);
  if (!truth) return row["error"] = truth.error().describe(), row;
  const auto naive = eval::rtkOnlyPoses(sessions, project);
  row["sessions"] = json::array();
  bool any_flag = !run->flags.empty();
  for (size_t s = 0; s < sessions.size(); ++s) {
    const auto gt = eval::readGroundTruth(sessions[s].folder);
    const auto& a = run->rtk[s];
    json codes = json::array();
    for (const auto* f : run->flagsOf(int(s))) codes.push_back(f->code);
    row["sessions"].push_back(
        {{"name", sessions[s].info.name},
         {"offset_error_ms",
          a.ok && gt ? 1000 * std::abs(run->finalClockOffset(int(s)) - gt->rtk_time_offset_s)
                     : std::nan("")},
         {"offset_error_rtk_stage_ms",
          a.ok && gt ? 1000 * std::abs(a.offset_s - gt->rtk_time_offset_s) : std::nan("")},
         {"rtk_fit_m", a.ok ? a.check.fixed_rmse_m : std::nan("")},
         {"rtk_to_scene_rmse_m", a.ok ? a.residual_rmse_m : std::nan("")},
         {"status", rtkStatus(*run, int(s))},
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
  auto cache = eval::loadScanCache(sessions, 2);
  if (!cache) return row["error"] = cache.error().describe(), row;
  const auto awd = [&](const std::vector<Trajectory>& poses) {
    return eval::evaluateMap(eval::assembleMap(*cache, poses, Eigen::Isometry3d::Identity(), 0.2),
                             truth->reference)
        .awd_m;
  };
  const double awd_full = awd(run->poses), awd_floor = awd(truth->poses);
  // Connectivity: every pair whose footprints overlap by ≥ 20 % in one scene.
  const auto pairs = eval::overlappingPairs(truth->poses, 0.2);
  size_t connected = 0;
  for (const auto& [a, b] : pairs)
    connected += run->scene_graph.graph.scene_of_session[size_t(a)] ==
                 run->scene_graph.graph.scene_of_session[size_t(b)];
  row["ate_m"] = e.ate_m, row["ate_raw_m"] = e_raw.ate_m, row["ate_rtk_only_m"] = e_rtk.ate_m;
  row["awd_m"] = awd_full, row["awd_floor_m"] = awd_floor, row["awd_ratio"] = awd_full / awd_floor;
  row["overlapping_pairs"] = pairs.size(), row["connected_pairs"] = connected;
  row["flagged"] = any_flag;
  row["relief_m"] = relief_m;
  row["worse_than_baselines"] = e.ate_m > e_raw.ate_m && e.ate_m > e_rtk.ate_m;
  row["flags"] = json::array();
  for (const auto& f : run->flags) row["flags"].push_back(f.code + ": " + f.message);
  return row;
}

// The table the issue asks for: worst / p95 / median of each metric, and the target counts.
json summariseSurveys(const json& surveys) {
  std::vector<double> offset_rtk_stage, offset, offset_unflagged, ate_session, ate_unflagged,
      ate_fixed, awd, fit;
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
      if (s.contains("offset_error_rtk_stage_ms") && s["offset_error_rtk_stage_ms"].is_number())
        offset_rtk_stage.push_back(s["offset_error_rtk_stage_ms"]);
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
          {"offset_error_rtk_stage_ms", summary(offset_rtk_stage)},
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

Expected<json> injectedFaultTable(const std::vector<io::Session>& sessions, int faulty) {
  if (faulty < 0 || size_t(faulty) >= sessions.size())
    return fail(ErrorCode::InvalidArgument, "no session " + std::to_string(faulty) + " to corrupt");
  if (!sessions[size_t(faulty)].hasRtk())
    return fail(ErrorCode::NoRtkFix, "the session to corrupt has no RTK",
                sessions[size_t(faulty)].folder);
  auto sg = graph::buildSceneGraph(sessions);
  if (!sg) return tl::unexpected(sg.error());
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
  for (const auto& c : cases) {
    auto corrupted = sessions;
    if (c.bias_m > 0) {
      auto& rtk = corrupted[size_t(faulty)].rtk;
      const io::EnuFrame frame(rtk.front().position);
      for (auto& x : rtk)
        x.position = frame.toGeodetic(frame.toEnu(x.position) +
                                      Eigen::Vector3d(0.8 * c.bias_m, 0.6 * c.bias_m, 0));
    }
    // The clean scene graph without its own-frame RTK: the RTK stage aligns the corrupted RTK.
    RunOptions run_options;
    run_options.precomputed_scene_graph = &*sg;
    run_options.until = Stage::Coarse;
    if (c.clock_s > 0) run_options.injected_clock_error_s[faulty] = c.clock_s;
    auto run = runPipeline(corrupted, run_options);
    if (!run) return tl::unexpected(run.error());
    auto truth = eval::readSurveyTruth(sessions, io::EnuFrame(run->origin));
    if (!truth) return tl::unexpected(truth.error());
    std::vector<double> ates;
    for (size_t s = 0; s < sessions.size(); ++s)
      ates.push_back(ate(run->coarse_poses[s], truth->poses[s]));
    if (clean.empty()) clean = ates;
    double worst_ratio = 0.0;
    for (size_t s = 0; s < ates.size(); ++s)
      if (int(s) != faulty) worst_ratio = std::max(worst_ratio, ates[s] / clean[s]);
    const std::string status = rtkStatus(*run, faulty);
    json flags = json::array();
    for (const auto& f : run->flags) flags.push_back(f.code + ": " + f.message);
    out.push_back({{"fault", c.label},
                   {"faulty_session", sessions[size_t(faulty)].info.name},
                   {"faulty_ate_m", ates[size_t(faulty)]},
                   {"faulty_status", status},
                   {"ate_m", ates},
                   {"clean_ate_m", clean},
                   {"others_worst_ratio", worst_ratio},
                   {"flags", flags}});
  }
  return out;
}

}  // namespace umf::pipeline
