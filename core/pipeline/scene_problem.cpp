#include "pipeline/scene_problem.h"

#include <algorithm>
#include <array>
#include <map>

#include "common/rigid_align.h"

namespace umf::pipeline {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

bool rtkUsedByCoarse(const RunResult& r, const SceneOutcome& scene, bool use_rtk, int s) {
  const bool dropped = std::find(r.rtk_dropped_by_coarse.begin(), r.rtk_dropped_by_coarse.end(),
                                 s) != r.rtk_dropped_by_coarse.end();
  return use_rtk && scene.georeferenced && r.rtk[size_t(s)].usable() && !dropped;
}

// Half the median time between a session's keyframes (1 s without two keyframes).
double halfKeyframeInterval(const graph::KeyframeSet& set, int s) {
  const auto& ids = set.by_session[size_t(s)];
  if (ids.size() < 2) return 1.0;
  std::vector<double> gaps;
  for (size_t k = 1; k < ids.size(); ++k)
    gaps.push_back(set.keyframes[ids[k]].t_s - set.keyframes[ids[k - 1]].t_s);
  return 0.5 * median(gaps);
}

}  // namespace

bool sceneGeoreference(const std::vector<int>& members, const std::vector<Trajectory>& root_poses,
                       const std::vector<rtk::SessionRtkResult>& rtk, Eigen::Isometry3d& T_enu_root,
                       double& rmse, bool with_rejected) {
  std::vector<Eigen::Vector3d> src, dst;
  for (int s : members) {
    if (with_rejected ? !rtk[size_t(s)].ok : !rtk[size_t(s)].usable()) continue;
    const auto& pred = rtk[size_t(s)].predictions;
    for (size_t i = 0; i < pred.size(); i += 2)
      if (pred[i].valid && !pred[i].in_gap)
        src.push_back(root_poses[size_t(s)][i].T_world_body.translation()),
            dst.push_back(pred[i].mean);
  }
  const auto fit = rigidAlign(src, dst, AlignMode::Auto);
  if (!fit.ok) return false;
  T_enu_root = fit.T_dst_src, rmse = fit.rmse_m;
  return true;
}

optim::Problem sceneProblem(const std::vector<io::Session>& sessions, const RunResult& r,
                            const SceneOutcome& scene, bool use_rtk, const std::vector<int>& fixed,
                            std::vector<size_t>& keyframes_out) {
  optim::Problem problem;
  const auto& set = r.scene_graph.keyframes;
  std::map<size_t, size_t> local;  // global keyframe -> problem keyframe
  for (int s : scene.sessions) {
    optim::Track track;
    track.session = s;
    track.fixed = std::find(fixed.begin(), fixed.end(), s) != fixed.end();
    track.odometry = &sessions[size_t(s)].poses;
    for (size_t g : set.by_session[size_t(s)]) {
      const auto& kf = set.keyframes[g];
      local[g] = problem.keyframe_poses.size();
      track.keyframe_scans.push_back(kf.scan);
      track.keyframes.push_back(problem.keyframe_poses.size());
      problem.keyframe_poses.push_back(r.initial_poses[size_t(s)][kf.scan].T_world_body);
      keyframes_out.push_back(g);
      optim::FramePoints frame;
      frame.points = &kf.cloud;
      frame.T_body_cloud = (kf.T_odom_body.inverse() * kf.T_odom_submap).cast<float>();
      problem.frames.push_back(frame);
    }
    const auto& a = r.rtk[size_t(s)];
    const auto bias = r.rtk_bias_by_coarse.find(s);
    const Eigen::Vector3d shift =
        bias != r.rtk_bias_by_coarse.end() ? bias->second : Eigen::Vector3d::Zero();
    // Inside a dropout the GP only interpolates between the fixes on either side, and its
    // predictions there are one correlated guess, not measurements; the odometry bridges it.
    if (rtkUsedByCoarse(r, scene, use_rtk, s)) {
      const auto velocity = rtk::predictionVelocities(a.predictions);
      const double sigma2 = a.offset_sigma_s * a.offset_sigma_s;
      for (size_t i = 0; i < a.predictions.size(); ++i)
        if (a.predictions[i].valid && !a.predictions[i].in_gap)
          track.rtk.push_back({i, a.predictions[i].mean - shift,
                               a.predictions[i].variance.asDiagonal(),
                               a.predictions[i].fix != io::FixType::RtkFixed, velocity[i],
                               sigma2 * velocity[i].cwiseAbs2()});
      // Only an uncertain offset is corrected in the graph: there the odometry's shape, which
      // decides the correction, biases it by a few ms (3–8 ms on the presets, whose RTK-stage
      // offsets are 0–4 ms off), which is worth it only against a larger σ.
      if (a.offset_uncertain) track.clock_sigma_s = a.offset_sigma_s;
    }
    problem.tracks.push_back(std::move(track));
  }
  for (const auto& loop : r.scene_graph.loops) {
    if (!loop.accepted) continue;
    const auto ia = local.find(loop.kf_a), ib = local.find(loop.kf_b);
    if (ia == local.end() || ib == local.end()) continue;
    problem.loops.push_back({ia->second, ib->second, loop.T_a_b, loop.information});
  }
  return problem;
}

std::vector<std::vector<bool>> heldScans(const std::vector<io::Session>& sessions,
                                         const RunResult& r, const SceneOutcome& scene,
                                         bool use_rtk) {
  std::vector<std::vector<bool>> held(sessions.size());
  for (int s : scene.sessions) {
    auto& mask = held[size_t(s)];
    mask.assign(sessions[size_t(s)].poses.size(), false);
    if (!rtkUsedByCoarse(r, scene, use_rtk, s)) continue;
    const auto& pred = r.rtk[size_t(s)].predictions;
    for (size_t i = 0; i < pred.size() && i < mask.size(); ++i)
      mask[i] = pred[i].valid && !pred[i].in_gap && pred[i].fix == io::FixType::RtkFixed;
  }
  const auto& set = r.scene_graph.keyframes;
  auto inScene = [&](int s) { return !held[size_t(s)].empty(); };
  auto holdAround = [&](const graph::Keyframe& kf) {
    auto& mask = held[size_t(kf.session)];
    const auto& poses = sessions[size_t(kf.session)].poses;
    const double h = halfKeyframeInterval(set, kf.session);
    bool changed = false;
    for (size_t i = 0; i < poses.size(); ++i)
      if (std::abs(poses[i].t_s - kf.t_s) <= h && !mask[i]) mask[i] = true, changed = true;
    return changed;
  };
  // A loop passes holding on from one session to the other; repeated until nothing changes.
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& loop : r.scene_graph.loops) {
      if (!loop.accepted || loop.kind != graph::LoopKind::Inter) continue;
      const auto &a = set.keyframes[loop.kf_a], &b = set.keyframes[loop.kf_b];
      if (!inScene(a.session) || !inScene(b.session)) continue;
      const bool a_held = held[size_t(a.session)][a.scan], b_held = held[size_t(b.session)][b.scan];
      if (a_held && !b_held) changed |= holdAround(b);
      if (b_held && !a_held) changed |= holdAround(a);
    }
  }
  return held;
}

Eigen::Isometry3d startWindowFrameChange(const Trajectory& odometry, const Trajectory& root,
                                         const rtk::SessionRtkResult& own,
                                         const rtk::TimeAlignmentConfig& config,
                                         const Eigen::Isometry3d& rigid) {
  const auto& window = own.odometry_window;
  const double t0 = window.t_start_s - config.hover_lead_s,
               t1 = window.t_s.empty() ? t0 : window.t_s.back();
  std::vector<Eigen::Vector3d> src, dst, all_src, all_dst;
  for (size_t i = 0; i < odometry.size() && i < root.size(); ++i) {
    all_src.push_back(odometry[i].T_world_body.translation());
    all_dst.push_back(root[i].T_world_body.translation());
    if (odometry[i].t_s >= t0 && odometry[i].t_s <= t1)
      src.push_back(all_src.back()), dst.push_back(all_dst.back());
  }
  auto fit = rigidAlign(src, dst, AlignMode::Auto);
  if (!fit.ok) fit = rigidAlign(all_src, all_dst, AlignMode::Auto);
  return fit.ok ? fit.T_dst_src : rigid;
}

rtk::SessionRtkResult withClockError(const rtk::SessionRtkInput& input, const io::EnuFrame& frame,
                                     rtk::TimeAlignmentConfig config, double offset_s,
                                     double sigma_s) {
  config.estimate_offset = false, config.nominal_offset_s = offset_s;
  config.nominal_offset_sigma_s = sigma_s;
  auto result = rtk::alignSessionRtk(input, frame, config);
  result.rejected = result.ok && result.check.suspect;
  if (result.rejected)
    result.message = input.name + ": RTK rejected: " + result.check.reason +
                     "; its RTK is left out of the georeference and the coarse graph";
  return result;
}

void applyScenePoses(const optim::Problem& problem, const std::vector<Eigen::Isometry3d>& kf_poses,
                     std::vector<Trajectory>& poses) {
  for (const auto& track : problem.tracks)
    poses[size_t(track.session)] = optim::correctedScanPoses(track, kf_poses);
}

std::vector<SessionConsistency> sessionConsistency(const optim::Problem& p,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const Eigen::Vector3d& lever_arm) {
  std::vector<SessionConsistency> out(p.tracks.size());
  std::vector<size_t> track_of(poses.size(), 0);
  for (size_t t = 0; t < p.tracks.size(); ++t) {
    out[t].session = p.tracks[t].session;
    for (size_t k : p.tracks[t].keyframes) track_of[k] = t;
  }
  std::vector<std::vector<double>> loop_errors(p.tracks.size());
  for (const auto& loop : p.loops) {
    const size_t ta = track_of[loop.a], tb = track_of[loop.b];
    if (ta == tb) continue;
    const Eigen::Isometry3d T_a_b = poses[loop.a].inverse() * poses[loop.b];
    const double e = (T_a_b.translation() - loop.T_a_b.translation()).norm();
    loop_errors[ta].push_back(e), loop_errors[tb].push_back(e);
  }
  for (size_t t = 0; t < p.tracks.size(); ++t) {
    out[t].inter_loops = loop_errors[t].size();
    out[t].loop_error_m = median(loop_errors[t]);
    const auto& track = p.tracks[t];
    if (track.rtk.empty()) continue;
    const Trajectory scans = optim::correctedScanPoses(track, poses);
    double sum = 0.0;
    for (const auto& obs : track.rtk) {
      const Eigen::Vector3d r =
          scans[obs.scan].T_world_body * lever_arm - obs.meanAt(track.clock_correction_s);
      sum += r.dot(obs.covariance.ldlt().solve(r)) / 3.0;
    }
    out[t].rtk_factors = track.rtk.size();
    out[t].rtk_whitened_rms = std::sqrt(sum / double(track.rtk.size()));
  }
  return out;
}

Eigen::Vector3d rtkBias(const optim::Problem& p, const optim::StepResult& step, int s,
                        const std::vector<rtk::GpPrediction>& rtk) {
  std::vector<int> session_of(step.keyframe_poses.size(), -1);
  std::vector<size_t> scan_of(step.keyframe_poses.size(), 0);
  for (const auto& t : p.tracks)
    for (size_t j = 0; j < t.keyframes.size(); ++j)
      session_of[t.keyframes[j]] = t.session, scan_of[t.keyframes[j]] = t.keyframe_scans[j];
  std::array<std::vector<double>, 3> d;
  for (const auto& loop : p.loops) {
    const auto& poses = step.keyframe_poses;
    // mine: the keyframe of s; implied: its pose from the other end of the loop.
    size_t mine = 0;
    Eigen::Isometry3d implied;
    if (session_of[loop.a] == s && session_of[loop.b] != s)
      mine = loop.a, implied = poses[loop.b] * loop.T_a_b.inverse();
    else if (session_of[loop.b] == s && session_of[loop.a] != s)
      mine = loop.b, implied = poses[loop.a] * loop.T_a_b;
    else
      continue;
    const auto& prediction = rtk[scan_of[mine]];
    if (!prediction.valid || prediction.in_gap) continue;
    const Eigen::Vector3d r = prediction.mean - implied.translation();
    for (int k = 0; k < 3; ++k) d[size_t(k)].push_back(r[k]);
  }
  return {median(d[0]), median(d[1]), median(d[2])};
}

double worstLoopError(const std::vector<SessionConsistency>& stats) {
  double worst = 0.0;
  for (const auto& c : stats)
    if (c.inter_loops >= 3) worst = std::max(worst, c.loop_error_m);
  return worst;
}

}  // namespace umf::pipeline
