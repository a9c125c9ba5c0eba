#include "pipeline/report_json.h"

#include <nlohmann/json.hpp>

#include "common/memory.h"
#include "common/versions.h"
#include "eval/checkpoint_json.h"
#include "optim/pose_graph.h"
#include "pipeline/parameters.h"
#include "pipeline/report_parts.h"
#include "pipeline/rtk_json.h"

namespace umf::pipeline {
namespace {

// The parameters whose value differs from the default, as the project file names them.
nlohmann::json changedParameters(const RunOptions& options) {
  nlohmann::json out = nlohmann::json::array();
  const RunOptions defaults;
  for (const auto& spec : parameterSpecs()) {
    const double value = parameterValue(spec, options), standard = parameterValue(spec, defaults);
    if (value != standard)
      out.push_back(
          {{"group", spec.group}, {"name", spec.name}, {"value", value}, {"default", standard}});
  }
  return out;
}

}  // namespace

std::string fullReportJson(const std::vector<io::Session>& sessions, const RunResult& r,
                           const RunOptions& options, const ReportExtras& extras) {
  auto text = nlohmann::json::parse(reportJson(sessions, r, extras.crs, peakRssMb()));
  nlohmann::json overlap = nlohmann::json::array();
  if (extras.overlap)
    for (const auto& p : *extras.overlap)
      overlap.push_back({{"session_a", sessions[size_t(p.session_a)].info.name},
                         {"session_b", sessions[size_t(p.session_b)].info.name},
                         {"area_m2", p.overlap_area_m2},
                         {"area_a_m2", p.area_a_m2},
                         {"area_b_m2", p.area_b_m2},
                         {"dz_mean_m", p.dz_mean_m},
                         {"dz_abs_p95_m", p.dz_abs_p95_m},
                         {"separation_mean_m", p.separation_mean_m},
                         {"separation_p95_m", p.separation_p95_m}});
  text["overlap_qa"] = std::move(overlap);
  if (extras.checkpoints)
    text["checkpoints"] = eval::checkpointJson(*extras.checkpoints, extras.checkpoints_file);
  text["parameters_changed"] = changedParameters(options);
  text["software"] = {{"version", projectVersion()}};
  for (const auto& [name, version] : coreLibraryVersions()) text["software"][name] = version;
  return text.dump(2);
}

namespace {

nlohmann::json fixSharesJson(const io::FixShares& f) {
  return {{"epochs", f.epochs},
          {"fixed_share", f.fixed},
          {"float_share", f.floating},
          {"single_share", f.single}};
}

nlohmann::json matrixJson(const Eigen::Matrix4d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a.push_back(m(i, j));
  return a;
}

// A session's unheld stretches, the worst first, at most five (times on its own clock).
nlohmann::json unheldSpansJson(const RunResult& r, size_t s) {
  nlohmann::json out = nlohmann::json::array();
  if (s >= r.unheld_spans.size()) return out;
  auto spans = r.unheld_spans[s];
  std::sort(spans.begin(), spans.end(),
            [](const auto& a, const auto& b) { return a.predicted_error_m > b.predicted_error_m; });
  spans.resize(std::min<size_t>(spans.size(), 5));
  for (const auto& span : spans)
    out.push_back({{"start_s", span.start_s},
                   {"end_s", span.end_s},
                   {"length_m", span.length_m},
                   {"bridged", span.bridged},
                   {"predicted_error_m", span.predicted_error_m},
                   {"windows", span.windows},
                   {"extrapolated", span.extrapolated},
                   {"measured_length_m", span.measured_length_m}});
  return out;
}

}  // namespace

nlohmann::json consistencyJson(const std::vector<io::Session>& sessions,
                               const std::vector<SessionConsistency>& stats) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : stats)
    out.push_back({{"session", sessions[size_t(c.session)].info.name},
                   {"inter_loops", c.inter_loops},
                   {"loop_error_median_m", c.loop_error_m},
                   {"rtk_factors", c.rtk_factors},
                   {"rtk_whitened_rms", c.rtk_whitened_rms}});
  return out;
}

std::string rtkStatus(const RunResult& r, int s) {
  const auto& a = r.rtk[size_t(s)];
  if (!a.ok) return "none";
  const auto& dropped = r.rtk_dropped_by_coarse;
  if (std::find(dropped.begin(), dropped.end(), s) != dropped.end()) return "rtk_rejected";
  if (r.rtk_bias_by_coarse.count(s)) return "rtk_bias_corrected";
  if (a.rejected) return a.forced ? "rtk_forced" : "rtk_rejected";
  return a.check.suspect ? "suspect" : "ok";
}

namespace {

// The loop's ICP translation σ along its best, middle and worst constrained directions; null
// for a loop without an information matrix (never measured by ICP).
nlohmann::json translationSigmasJson(const Matrix6d& information) {
  const std::optional<Eigen::Vector3d> sigma = optim::translationSigmas(information);
  if (!sigma) return nullptr;
  return {sigma->x(), sigma->y(), sigma->z()};
}

}  // namespace

nlohmann::json loopScoresJson(const graph::Loop& l) {
  return {{"kind", l.kind == graph::LoopKind::Inter ? "inter" : "intra"},
          {"accepted", l.accepted},
          {"verified", l.verified},
          {"reason", l.reason},
          {"manual", l.manual},
          {"rtk_proposed", l.rtk_proposed},
          {"votes", l.votes},
          {"consistent_pairs", l.consistent_pairs},
          {"plane_overlap", l.plane_overlap},
          {"icp_fitness", l.icp_fitness},
          {"icp_rmse_m", l.icp_rmse_m},
          {"icp_roughness_m", l.icp_roughness_m},
          {"odometry_disagreement_m", l.odometry_disagreement_m},
          {"ransac_residual_m", l.ransac_residual_m},
          {"local_disagreement_m", l.local_disagreement_m},
          {"rtk_disagreement_m", l.rtk_disagreement_m},
          {"tilt_deg", l.tilt_deg},
          {"translation_sigma_m", translationSigmasJson(l.information)}};
}

nlohmann::json stepJson(const optim::StepResult& s) {
  nlohmann::json f = nlohmann::json::array();
  for (const auto& t : s.factors)
    f.push_back({{"type", t.type},
                 {"count", t.count},
                 {"cost_before", t.cost_before},
                 {"cost_after", t.cost_after},
                 {"rms_before", t.rms_before},
                 {"rms_after", t.rms_after}});
  return {{"ok", s.ok},
          {"message", s.message},
          {"cost_before", s.cost_before},
          {"cost_after", s.cost_after},
          {"iterations", s.iterations},
          {"seconds", s.seconds},
          {"planes", s.planes},
          {"plane_points", s.plane_points},
          {"mean_thickness_m", s.mean_thickness_m},
          {"factors", f}};
}

std::string reportJson(const std::vector<io::Session>& sessions, const RunResult& r,
                       const std::string& crs, double peak_rss_mb) {
  nlohmann::json j;
  j["enu_origin"] = {r.origin.lat_deg, r.origin.lon_deg, r.origin.alt_m};
  j["georeferenced"] = r.has_origin;
  j["crs"] = crs;
  j["stage_reached"] = stageName(r.reached);
  const auto& sg = r.scene_graph;
  j["sessions"] = nlohmann::json::array();
  for (size_t s = 0; s < sessions.size(); ++s) {
    const auto& a = r.rtk[s];
    nlohmann::json e{
        {"name", sessions[s].info.name},
        {"id", sessions[s].info.id},
        {"scene", s < sg.graph.scene_of_session.size() ? sg.graph.scene_of_session[s] : 0},
        {"scans", sessions[s].poses.size()},
        {"keyframes", s < sg.keyframes.by_session.size() ? sg.keyframes.by_session[s].size() : 0},
        {"rtk_samples_used", a.ok ? a.samples_used : 0},
        {"rtk_to_scene_rmse_m", a.ok ? a.residual_rmse_m : 0.0},
        {"rtk_fixes", fixSharesJson(io::fixShares(sessions[s].rtk))}};
    if (a.ok) {
      e["time_offset_s"] = a.offset_s;
      e["time_offset_dtw_s"] = a.offset_dtw_s;
      e["time_offset_refined_s"] = a.offset_refined_s;
      e["time_offset_sigma_s"] = a.offset_sigma_s;
      // The coarse graph's correction of that offset (null where it did not estimate one) and
      // the offset the delivered map uses.
      const auto correction = r.clock_corrections_by_coarse.find(int(s));
      e["time_offset_graph_correction_s"] = correction != r.clock_corrections_by_coarse.end()
                                                ? nlohmann::json(correction->second)
                                                : nlohmann::json(nullptr);
      e["time_offset_final_s"] = r.finalClockOffset(int(s));
      e["clock_search"] = clockEvidenceJson(a.clock);
      e["rtk_check"] = selfCheckJson(a.check);
      e["gp"] = {{"length_s", a.gp.hyper.length_s},
                 {"sigma_f_m", a.gp.hyper.sigma_f_m},
                 {"lambda", a.gp.hyper.lambda},
                 {"log_likelihood", a.gp.log_likelihood}};
    } else {
      e["time_offset_s"] = nullptr;
    }
    e["rtk_status"] = rtkStatus(r, int(s));
    e["unheld_spans"] = unheldSpansJson(r, s);
    nlohmann::json codes = nlohmann::json::array();
    for (const Flag* f : r.flagsOf(int(s))) codes.push_back(f->code);
    e["flags"] = codes;
    j["sessions"].push_back(e);
  }
  j["scenes"] = nlohmann::json::array();
  for (const auto& scene : r.scenes) {
    nlohmann::json ids = nlohmann::json::array();
    for (int s : scene.sessions) ids.push_back(sessions[size_t(s)].info.id);
    nlohmann::json fine = nlohmann::json::array();
    for (const auto& step : scene.fine) fine.push_back(stepJson(step));
    j["scenes"].push_back({{"id", scene.id},
                           {"root", sessions[size_t(scene.root)].info.id},
                           {"sessions", ids},
                           {"frame", scene.georeferenced ? "enu" : "odometry"},
                           {"rtk_fit_rmse_m", scene.rtk_fit_rmse_m},
                           {"coarse", stepJson(scene.coarse)},
                           {"consistency", consistencyJson(sessions, scene.consistency)},
                           {"fine", fine}});
  }
  j["loops"] = nlohmann::json::array();
  for (const auto& l : sg.loops) {
    auto loop = loopScoresJson(l);
    loop["session_a"] = sessions[size_t(l.session_a)].info.id, loop["time_a"] = l.time_a;
    loop["session_b"] = sessions[size_t(l.session_b)].info.id, loop["time_b"] = l.time_b;
    loop["user_accepted"] = l.forced && !l.manual;
    loop["T_a_b"] = matrixJson(l.T_a_b.matrix());
    j["loops"].push_back(std::move(loop));
  }
  j["loop_statistics"] = {{"keyframes", sg.keyframes.keyframes.size()},
                          {"candidates", sg.stats.candidates},
                          {"descriptor_verified", sg.stats.descriptor_verified},
                          {"icp_verified", sg.stats.icp_verified},
                          {"descriptor_ms_per_keyframe", sg.keyframes.descriptor_ms_per_keyframe},
                          {"retrieval_ms_per_query", sg.stats.retrieval_ms_per_query},
                          {"icp_ms_per_loop", sg.stats.icp_ms_per_loop}};
  j["root_frame_refinement"] = {{"enabled", !sg.graph.T_root_keyframe.empty()},
                                {"scenes_refined", sg.root_frame.scenes_refined},
                                {"loops_used", sg.root_frame.loops_used},
                                {"loops_dropped", sg.root_frame.loops_dropped},
                                {"iterations", sg.root_frame.iterations},
                                {"seconds", sg.root_frame.seconds}};
  j["flags"] = nlohmann::json::array();
  for (const auto& f : r.flags)
    j["flags"].push_back(
        {{"code", f.code},
         {"session",
          f.session >= 0 ? nlohmann::json(sessions[size_t(f.session)].info.name) : nullptr},
         {"other_session", f.other_session >= 0
                               ? nlohmann::json(sessions[size_t(f.other_session)].info.name)
                               : nullptr},
         {"figure", f.figure},
         {"unit", f.unit},
         {"stage", stageName(f.stage)},
         {"message", f.message}});
  j["timings_s"] = nlohmann::json::object();
  for (const auto& [k, v] : r.timings_s) j["timings_s"][k] = v;
  j["stage_timings"] = nlohmann::json::array();
  for (const auto& t : r.stage_timings)
    j["stage_timings"].push_back({{"name", t.name},
                                  {"wall_s", t.wall_s},
                                  {"cpu_s", t.cpu_s},
                                  {"cpu_per_wall", t.parallelism()},
                                  {"items", t.items},
                                  {"unit", t.unit},
                                  {"items_per_s", t.itemsPerSecond()},
                                  {"summed_over_threads", t.summed_over_threads},
                                  {"rss_mb", t.rss_mb},
                                  {"peak_rss_mb", t.peak_rss_mb}});
  j["peak_rss_mb"] = peak_rss_mb;
  j["warnings"] = r.warnings;
  return j.dump(2) + "\n";
}

}  // namespace umf::pipeline
