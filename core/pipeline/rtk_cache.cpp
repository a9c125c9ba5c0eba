#include "pipeline/rtk_cache.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "pipeline/rtk_json.h"
#include "project/project.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace umf::pipeline {
std::string fileStamp(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !fs::exists(path, ec)) return "-";
  return std::to_string(fs::file_size(path, ec)) + "@" +
         std::to_string(fs::last_write_time(path, ec).time_since_epoch().count());
}

std::string rtkCacheKey(const io::Session& s, const io::Geodetic& o,
                        const rtk::TimeAlignmentConfig& c) {
  std::ostringstream text;
  text.precision(17);
  text << "rtk-alignment-v7|" << s.folder << "|" << fileStamp(s.folder + "/poses.txt") << "|"
       << fileStamp(s.rtk_path) << "|" << s.poses.size() << "|" << s.rtk.size() << "|" << o.lat_deg
       << "," << o.lon_deg << "," << o.alt_m << "|" << c.window.speed_threshold_mps << ","
       << c.window.speed_baseline_s << "," << c.window.window_s << "," << c.dtw_window_s << ","
       << c.dtw.band << "," << c.estimate_offset << "," << c.refine << "," << c.refine_half_range_s
       << "," << c.refine_window_s << "," << c.gp.neighbours_each_side << "," << int(c.align_mode)
       << "|" << c.clock.enabled << "," << c.clock.half_range_s << "," << c.clock.wide_half_range_s
       << "," << c.clock.suspect_ratio << "," << c.clock.suspect_floor_m << ","
       << c.clock.max_spread_s << "," << c.clock.segment_s << "," << c.clock.check_segment_s << ","
       << c.clock.excitation_window_s << "," << c.clock.keep_startup_within_s << ","
       << c.clock.keep_startup_tolerance_m << "," << c.clock.pooled_refinement << ","
       << c.clock.pooled_segment_s << "," << c.clock.pooled_half_range_s << ","
       << c.clock.residual_correlation_s << "," << c.clock.max_along_track_sigma_m << ","
       << c.clock.keep_startup_max_ratio << "," << c.clock.pooled_drift_degree << ","
       << c.clock.startup_max_disagreement_s << "," << c.clock.score_fixed_min_fraction << ","
       << c.clock.pooled_min_segments;
  return project::hashText(text.str());
}

void saveRtkCache(const std::string& path, const std::string& key, const rtk::SessionRtkResult& r) {
  if (!r.ok) return;
  const Eigen::Matrix4d T = r.T_root_enu.matrix();
  json j = {
      {"input_hash", key},
      {"offset_dtw_s", r.offset_dtw_s},
      {"offset_refined_s", r.offset_refined_s},
      {"offset_s", r.offset_s},
      {"gp", {r.gp.hyper.length_s, r.gp.hyper.sigma_f_m, r.gp.hyper.lambda, r.gp.log_likelihood}},
      {"T_root_enu", std::vector<double>(T.data(), T.data() + 16)},
      {"yaw_only", r.yaw_only},
      {"residual", {r.residual_rmse_m, r.residual_max_m, r.residual_fixed_rmse_m}},
      {"counts", {r.samples_used, r.pairs_used}},
      {"offset_sigma_s", r.offset_sigma_s},
      {"rejected", r.rejected},
      {"clock", clockEvidenceJson(r.clock)},
      {"check", selfCheckJson(r.check)}};
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  // A cache is an optimisation: a failed write only costs the next run the alignment again.
  (void)writeFileAtomically(path, j.dump(1));
}

std::optional<rtk::SessionRtkResult> loadRtkCache(const std::string& path, const std::string& key,
                                                  const io::Session& s, const io::EnuFrame& frame,
                                                  const rtk::TimeAlignmentConfig& c) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    const json j = json::parse(in);
    if (j.at("input_hash") != key) return std::nullopt;
    rtk::SessionRtkResult r;
    r.offset_dtw_s = j.at("offset_dtw_s"), r.offset_refined_s = j.at("offset_refined_s"),
    r.offset_s = j.at("offset_s");
    const auto gp = j.at("gp").get<std::vector<double>>();
    r.gp.hyper = {gp.at(0), gp.at(1), gp.at(2)};
    r.gp.log_likelihood = gp.at(3);
    const auto T = j.at("T_root_enu").get<std::vector<double>>();
    r.T_root_enu.matrix() = Eigen::Map<const Eigen::Matrix4d>(T.data());
    r.yaw_only = j.at("yaw_only");
    const auto residual = j.at("residual").get<std::vector<double>>();
    r.residual_rmse_m = residual.at(0), r.residual_max_m = residual.at(1),
    r.residual_fixed_rmse_m = residual.at(2);
    r.samples_used = j.at("counts")[0], r.pairs_used = j.at("counts")[1];
    r.offset_sigma_s = j.at("offset_sigma_s");
    r.rejected = j.at("rejected");
    r.clock = clockEvidenceFromJson(j.at("clock"));
    r.check = selfCheckFromJson(j.at("check"));
    // Rebuild what is cheap: the per-scan GP predictions and their root-frame form.
    std::vector<rtk::GpSample> samples;
    for (const auto& x : s.rtk)
      samples.push_back({x.t_s, frame.toEnu(x.position), x.sigma_h_m, x.sigma_v_m, x.fix});
    std::vector<double> queries;
    for (const auto& p : s.poses) queries.push_back(p.t_s - r.offset_s);
    r.predictions = rtk::predict(samples, r.gp.hyper, queries, rtk::gpConfigFor(c.gp, s.rtk));
    rtk::addTimingVariance(r.predictions, r.offset_sigma_s);
    const Eigen::Matrix3d R = r.T_root_enu.linear();
    for (const auto& p : r.predictions) {
      r.mean_root.push_back(r.T_root_enu * p.mean);
      r.cov_root.push_back(R * p.variance.asDiagonal() * R.transpose());
    }
    // The plots' windows are cheap to rebuild too.
    rtk::TimedPositions odom, rtk_line;
    for (const auto& p : s.poses)
      odom.t_s.push_back(p.t_s), odom.p.push_back(p.T_world_body.translation());
    for (const auto& g : samples) rtk_line.t_s.push_back(g.t_s), rtk_line.p.push_back(g.position);
    rtk::MotionWindowConfig w = c.window;
    w.window_s = std::min(c.dtw_window_s, c.window.window_s);
    if (auto a = rtk::motionWindow(odom, w)) r.odometry_window = *a;
    if (auto b = rtk::motionWindow(rtk_line, w)) r.rtk_window = *b;
    r.ok = true;
    r.message = "from cache";
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // an unreadable cache is recomputed, never an error
  }
}

std::string rtkCachePath(const std::string& cache_dir, int session_id) {
  return (fs::path(cache_dir) / ("rtk_" + std::to_string(session_id) + ".json")).string();
}

rtk::OwnFrameRtk alignOwnFramesCached(const std::vector<io::Session>& sessions,
                                      const io::Geodetic& origin,
                                      const rtk::TimeAlignmentConfig& config,
                                      const std::string& cache_dir, const ProgressSink& progress,
                                      std::vector<std::string>* keys) {
  const io::EnuFrame frame(origin);
  std::vector<rtk::SessionRtkResult> known(sessions.size());
  std::vector<std::string> session_keys(sessions.size());
  if (!cache_dir.empty())
    for (size_t s = 0; s < sessions.size(); ++s) {
      session_keys[s] = rtkCacheKey(sessions[s], origin, config);
      const auto path = rtkCachePath(cache_dir, sessions[s].info.id);
      if (auto hit = loadRtkCache(path, session_keys[s], sessions[s], frame, config))
        known[s] = std::move(*hit);
    }
  auto out = rtk::alignOwnFrames(sessions, origin, config, progress, std::move(known));
  if (!cache_dir.empty() && !progress.cancelled())
    for (size_t s = 0; s < sessions.size(); ++s)
      if (!out.from_cache[s] && out.sessions[s].ok)
        saveRtkCache(rtkCachePath(cache_dir, sessions[s].info.id), session_keys[s],
                     out.sessions[s]);
  if (keys) *keys = std::move(session_keys);
  return out;
}

}  // namespace umf::pipeline
