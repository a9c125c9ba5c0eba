#include "pipeline/ablation.h"

#include <chrono>

#include "common/memory.h"
#include "common/rigid_align.h"
#include "eval/baselines.h"
#include "eval/map_assembly.h"
#include "eval/map_eval.h"
#include "eval/trajectory_eval.h"
#include "pipeline/report_parts.h"

namespace umf::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Poses in an odometry frame (LiDAR-only) are brought to ENU by the best rigid fit to the
// truth: the most favourable georeference such a result could get.
std::vector<Trajectory> alignedToTruth(const std::vector<Trajectory>& poses,
                                       const eval::SurveyTruth& truth) {
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t s = 0; s < poses.size(); ++s)
    for (size_t i = 0; i < poses[s].size(); i += 5)
      src.push_back(poses[s][i].T_world_body.translation()),
          dst.push_back(truth.poses[s][i].T_world_body.translation());
  const auto fit = rigidAlign(src, dst, AlignMode::Full);
  auto out = poses;
  for (auto& t : out)
    for (auto& p : t) p.T_world_body = fit.T_dst_src * p.T_world_body;
  return out;
}

// What each scene's fine stage did, step by step (why a step was dropped, the thickness).
nlohmann::json fineSteps(const RunResult& run) {
  nlohmann::json scenes = nlohmann::json::array();
  for (const auto& scene : run.scenes) {
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& step : scene.fine) steps.push_back(stepJson(step));
    scenes.push_back({{"scene", scene.id}, {"steps", steps}});
  }
  return scenes;
}

}  // namespace

nlohmann::json ablationColumns(const std::vector<io::Session>& session_list,
                               double nominal_clock_offset_s, const RunOptions& base,
                               const std::vector<AblationVariant>& variants,
                               ProgressSink& progress) {
  nlohmann::json out{{"columns", nlohmann::json::array()}};
  auto t0 = Clock::now();
  RunOptions full = base;
  auto with_st = runPipeline(session_list, full, progress);
  if (!with_st) return out["error"] = with_st.error().describe(), out;
  const double full_s = secondsSince(t0);
  const io::EnuFrame project(with_st->origin);
  auto truth = eval::readSurveyTruth(session_list, project);
  if (!truth) return out["error"] = truth.error().describe(), out;
  auto cache = eval::loadScanCache(session_list, 2);
  if (!cache) return out["error"] = cache.error().describe(), out;
  const double sg_s = with_st->timings_s["scene_graph"];

  RunOptions no_st = base;
  no_st.time_alignment = false, no_st.until = Stage::Coarse;
  // Raw timestamps with the whole leap seconds a user would correct by hand: the preset's
  // nominal GNSS-minus-LiDAR epoch shift, not the per-session clock offset.
  no_st.nominal_clock_offset_s = nominal_clock_offset_s;
  no_st.precomputed_scene_graph = &with_st->scene_graph;
  no_st.precomputed_own_rtk = &with_st->own_rtk;
  t0 = Clock::now();
  auto without_st = runPipeline(session_list, no_st, progress);
  const double no_st_s = secondsSince(t0) + sg_s;
  // Raw: the sessions merged by their rigid session-pair transforms alone, as the paper's
  // baseline has them (the same scene graph without the loop-only root-frame refinement).
  RunOptions rigid = no_st;
  rigid.scene_graph.graph.refine_root_frame = false, rigid.until = Stage::Rtk;
  auto rigid_root = runPipeline(session_list, rigid, progress);
  RunOptions lidar = base;
  lidar.use_rtk = false, lidar.until = Stage::Coarse;
  // LiDAR-only: the scene graph without what RTK gave it (proposed loops, the RTK gate),
  // RANSAC and the session graph resolved again from the descriptor's loops alone.
  graph::SceneGraphResult lidar_graph = with_st->scene_graph;
  std::erase_if(lidar_graph.loops, [](const graph::Loop& l) { return l.rtk_proposed; });
  lidar_graph.rtk_prior = {};
  lidar.precomputed_scene_graph = &lidar_graph;
  t0 = Clock::now();
  auto lidar_only = runPipeline(session_list, lidar, progress);
  const double lidar_s = secondsSince(t0) + sg_s;
  if (!without_st || !lidar_only || !rigid_root) return out["error"] = "a baseline run failed", out;
  // RTK-only: each session alone, its odometry fitted to its own RTK (start-up window).
  t0 = Clock::now();
  const std::vector<Trajectory> rtk_only = eval::rtkOnlyPoses(session_list, project);
  const double rtk_s = secondsSince(t0);
  const double raw_s = sg_s + with_st->timings_s["rtk"];
  auto& cols = out["columns"];
  // Raw: the rigid scene-graph placement, georeferenced by the SVD on raw timestamps; then
  // the product's initialisation (rigid, then bent by the loops) georeferenced the same way.
  cols.push_back(mapColumn("raw", rigid_root->initial_poses, *truth, *cache, raw_s));
  cols.push_back(mapColumn("root_frame", without_st->initial_poses, *truth, *cache, raw_s));
  cols.push_back(mapColumn("coarse_without_st", without_st->poses, *truth, *cache, no_st_s));
  cols.push_back(mapColumn("coarse_with_st", with_st->coarse_poses, *truth, *cache,
                           raw_s + with_st->timings_s["coarse"]));
  cols.push_back(mapColumn("coarse_fine", with_st->poses, *truth, *cache, full_s));
  cols.back()["fine_steps"] = fineSteps(*with_st);
  cols.push_back(
      mapColumn("lidar_only", alignedToTruth(lidar_only->poses, *truth), *truth, *cache, lidar_s));
  cols.push_back(mapColumn("rtk_only", rtk_only, *truth, *cache, rtk_s));
  cols.push_back(mapColumn("truth_poses", truth->poses, *truth, *cache, 0.0));
  // Variants of the full method on the same scene graph: RTK alignment, coarse and fine again.
  for (const auto& v : variants) {
    RunOptions options = v.options;
    options.until = Stage::Fine;
    options.precomputed_scene_graph = &with_st->scene_graph;
    options.precomputed_own_rtk = &with_st->own_rtk;
    t0 = Clock::now();
    auto run = runPipeline(session_list, options, progress);
    if (!run) {
      out["variant_errors"][v.name] = run.error().describe();
      continue;
    }
    cols.push_back(
        mapColumn("fine[" + v.name + "]", run->poses, *truth, *cache, secondsSince(t0) + sg_s));
    cols.back()["fine_steps"] = fineSteps(*run);
    cols.push_back(mapColumn("coarse[" + v.name + "]", run->coarse_poses, *truth, *cache,
                             secondsSince(t0) + sg_s));
  }
  return out;
}

nlohmann::json mapColumn(const std::string& name, const std::vector<Trajectory>& poses,
                         const eval::SurveyTruth& truth, const eval::ScanCache& cache,
                         double seconds) {
  const auto map = eval::assembleMap(cache, poses, Eigen::Isometry3d::Identity(), 0.2);
  const auto m = eval::evaluateMap(map, truth.reference);
  const auto e = eval::trajectoryError(poses, truth.poses);
  return {{"column", name},
          {"awd_m", m.awd_m},
          {"scs", m.scs},
          {"voxels", m.voxels_compared},
          {"ate_m", e.ate_m},
          {"ate_aligned_m", e.ate_aligned_m},
          {"rpe_percent", e.rpe_percent},
          {"seconds", seconds},
          {"peak_rss_mb", peakRssMb()}};
}

}  // namespace umf::pipeline
