#include "pipeline/workspace.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>
#include <filesystem>

#include "pipeline/parameters.h"
#include "pipeline/rtk_cache.h"
#include "place/voxel_table.h"
#include "sim/survey.h"

namespace fs = std::filesystem;

namespace umf::pipeline {
namespace {

SessionSummary summarise(const io::Session& s, const rtk::SessionRtkResult& r) {
  SessionSummary m;
  m.name = s.info.name, m.folder = s.folder, m.id = s.info.id;
  m.scans = s.scanCount(), m.rtk_samples = s.rtk.size();
  m.duration_s = s.durationS(), m.length_m = pathLength(s.poses);
  const auto shares = io::fixShares(s.rtk);
  m.fixed_share = shares.fixed, m.float_share = shares.floating, m.single_share = shares.single;
  m.rtk_aligned = r.ok;
  m.time_offset_s = r.offset_s, m.time_offset_dtw_s = r.offset_dtw_s,
  m.rtk_rmse_m = r.residual_rmse_m;
  m.warnings = s.warnings;
  if (!r.ok && !r.message.empty()) m.warnings.push_back(r.message);
  return m;
}

}  // namespace

PointCloud sessionPreview(const io::Session& session, const Trajectory& poses,
                          const PreviewConfig& config, ProgressSink& progress) {
  place::VoxelTable<uint8_t> occupied;  // one point per preview voxel
  PointCloud out;
  const size_t n = std::min(poses.size(), session.scan_paths.size());
  const uint16_t id = uint16_t(std::max(1, session.info.id));
  const float inv = float(1.0 / config.voxel_m);
  for (size_t i = 0; i < n; i += size_t(std::max(1, config.scan_stride))) {
    if (progress.cancelled()) break;
    if (session.scan_paths[i].empty()) continue;
    auto scan = io::loadScan(session, i);
    if (!scan) continue;  // reported by the importer's own checks; the preview skips it
    const Eigen::Isometry3f T = poses[i].T_world_body.cast<float>();
    for (size_t k = 0; k < scan->size(); ++k) {
      const Eigen::Vector3f p = T * scan->points[k];
      const place::VoxelKey key = place::voxelKey(
          int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv)));
      const size_t before = occupied.size();
      occupied[key];
      if (occupied.size() == before) continue;
      out.points.push_back(p);
      out.intensity.push_back(scan->hasIntensity() ? scan->intensity[k] : 0.f);
      out.session_id.push_back(id);
      out.time_s.push_back(poses[i].t_s);  // the scan's time: colours by per-scan figures
    }
    progress.report(double(i) / double(n), "preview of " + session.info.name);
  }
  return out;
}

std::vector<PointCloud> sessionPreviews(const std::vector<io::Session>& sessions,
                                        const std::vector<Trajectory>& poses,
                                        const PreviewConfig& config, ProgressSink& progress) {
  std::vector<PointCloud> clouds(std::min(sessions.size(), poses.size()));
  ProgressSink silent = progress.silentChild();  // reports from several threads would race
  oneapi::tbb::parallel_for(size_t(0), clouds.size(), [&](size_t s) {
    clouds[s] = sessionPreview(sessions[s], poses[s], config, silent);
  });
  progress.report(1.0, "previews of the sessions");
  return clouds;
}

std::string projectCacheDir(const std::string& project_path) {
  if (project_path.empty()) return {};  // an unsaved project has nowhere to keep one
  std::error_code ec;
  const fs::path absolute = fs::absolute(project_path, ec);
  return ((ec ? fs::path(project_path) : absolute).parent_path() / ".umf-cache").string();
}

Expected<Workspace> openWorkspace(const std::string& path, const PreviewConfig& preview,
                                  ProgressSink& progress) {
  auto project = project::loadProject(path);
  if (!project) return tl::unexpected(project.error());
  return openWorkspace(*project, path, preview, progress);
}

Expected<Workspace> openWorkspace(const project::Project& project, const std::string& path,
                                  const PreviewConfig& preview, ProgressSink& progress) {
  Workspace w;
  w.project_path = path;
  w.project = project;
  const size_t count = w.project.sessions.size();
  // The project says which height reference the RTK sources that can carry either (ROS bags
  // from DJI: mean sea level) use, and the constant geoid separation to add.
  const io::ImportOptions import = importOptionsFor(w.project);
  for (size_t k = 0; k < count; ++k) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "opening cancelled", path);
    const auto& entry = w.project.sessions[k];
    progress.report(0.3 * double(k) / double(count), "importing " + entry.path);
    auto s = io::loadSession(entry.path, import);
    if (!s) {
      w.errors.push_back(s.error().describe());
      continue;
    }
    s->info.id = entry.id;
    w.sessions.push_back(std::move(*s));
  }
  std::vector<std::string> set_warnings;
  if (auto ok = io::checkSessionSet(w.sessions, set_warnings); !ok)
    return tl::unexpected(ok.error());
  w.errors.insert(w.errors.end(), set_warnings.begin(), set_warnings.end());
  w.origin = w.project.enu_origin ? w.project.enu_origin : io::defaultProjectOrigin(w.sessions);
  // Each session's RTK in its own frame, with the options the run's RTK stage will use (the
  // project's parameters): the run then reads the same cache instead of aligning again.
  if (w.origin) {
    progress.report(0.3, "aligning each session's RTK");
    rtk::TimeAlignmentConfig config;
    if (auto options = runOptionsFor(w.project, w.sessions)) config = options->rtk;
    config.estimate_offset = true, config.nominal_offset_s = 0.0;
    std::vector<std::string> keys;
    ProgressSink align_progress = progress.child(0.3, 0.6);
    w.own_rtk = alignOwnFramesCached(w.sessions, *w.origin, config, projectCacheDir(path),
                                     align_progress, &keys);
    for (size_t k = 0; k < w.sessions.size(); ++k)
      if (w.own_rtk.sessions[k].ok)
        w.project.caches["rtk/" + std::to_string(w.sessions[k].info.id)] = {
            keys[k], ".umf-cache/rtk_" + std::to_string(w.sessions[k].info.id) + ".json"};
  }
  w.own_rtk.sessions.resize(w.sessions.size());
  w.own_rtk.from_cache.resize(w.sessions.size(), false);
  for (size_t k = 0; k < w.sessions.size(); ++k) {
    const auto& r = w.own_rtk.sessions[k];
    Trajectory enu = w.sessions[k].poses;
    if (r.ok) {
      const Eigen::Isometry3d T_enu_odom = r.T_root_enu.inverse();
      for (auto& p : enu) p.T_world_body = T_enu_odom * p.T_world_body;
    }
    w.summaries.push_back(summarise(w.sessions[k], r));
    w.poses_enu.push_back(std::move(enu));
  }
  progress.report(0.6, "previews of the sessions");
  ProgressSink previews = progress.child(0.6, 1.0);
  for (const auto& cloud : sessionPreviews(w.sessions, w.poses_enu, preview, previews))
    w.preview.append(cloud);
  progress.report(1.0, "project open");
  return w;
}

Expected<std::string> ensureDemoProject(const std::string& folder, ProgressSink& progress) {
  const fs::path project_path = fs::path(folder) / "demo.umf.json";
  std::error_code ec;
  if (fs::exists(project_path, ec)) return project_path.string();
  auto preset = sim::preset("demo");
  auto survey =
      sim::simulateSurvey(*preset, {.seed = 1, .write_reference_map = true}, folder, progress);
  if (!survey) return tl::unexpected(survey.error());
  project::Project p;
  p.name = "UAV-MapFusion demo (simulated riverside town, 4 flights)";
  for (const auto& s : survey->sessions)
    p.sessions.push_back({s.folder, s.id, true, 0, false, false, ""});
  p.checkpoints_path = survey->checkpoints_file;
  if (auto ok = project::saveProject(p, project_path.string()); !ok)
    return tl::unexpected(ok.error());
  return project_path.string();
}

}  // namespace umf::pipeline
