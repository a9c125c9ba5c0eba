#pragma once
// The solvers' problems, assembled from a run's results, and the checks made on their
// solutions: used by the staged run (run.cpp) only.
#include <Eigen/Geometry>
#include <vector>

#include "io/session.h"
#include "optim/pose_graph.h"
#include "pipeline/run.h"
#include "rtk/time_alignment.h"

namespace umf::pipeline {

/// One rigid ENU ← root transform for a scene from the RTK-aligned sessions' scans (and the
/// rejected ones' too when `with_rejected`); false when too few scans have RTK.
bool sceneGeoreference(const std::vector<int>& members, const std::vector<Trajectory>& root_poses,
                       const std::vector<rtk::SessionRtkResult>& rtk, Eigen::Isometry3d& T_enu_root,
                       double& rmse, bool with_rejected = false);

/// Scene `scene`'s coarse / fine problem: a track per session (odometry, keyframes, RTK unless
/// left out), its loops, the keyframes' initial poses; `keyframes_out` gets the global index of
/// each problem keyframe. Sessions in `fixed` are held constant.
optim::Problem sceneProblem(const std::vector<io::Session>& sessions, const RunResult& r,
                            const SceneOutcome& scene, bool use_rtk, const std::vector<int>& fixed,
                            std::vector<size_t>& keyframes_out);

/// Where the RTK-to-scene SVD of a session's own-frame RTK alignment looked (its start-up
/// window), how its root-frame poses sit on its odometry: the rigid BFS transform `rigid` when
/// the root frame is rigid, the best rigid fit of the odometry onto the refined poses otherwise.
Eigen::Isometry3d startWindowFrameChange(const Trajectory& odometry, const Trajectory& root,
                                         const rtk::SessionRtkResult& own,
                                         const rtk::TimeAlignmentConfig& config,
                                         const Eigen::Isometry3d& rigid);

/// The RTK alignment at a given (wrong) clock offset, judged by the self-check as if the
/// estimator had returned it with σ `sigma_s` (the fault injection of the robustness
/// benchmark): that σ is carried into the predictions as the estimator's would be.
rtk::SessionRtkResult withClockError(const rtk::SessionRtkInput& input, const io::EnuFrame& frame,
                                     rtk::TimeAlignmentConfig config, double offset_s,
                                     double sigma_s);

/// The scan poses of every session of the problem after a solve of its keyframes.
void applyScenePoses(const optim::Problem& problem, const std::vector<Eigen::Isometry3d>& kf_poses,
                     std::vector<Trajectory>& poses);

/// Each session of a solved problem against its loops and its RTK.
std::vector<SessionConsistency> sessionConsistency(const optim::Problem& p,
                                                   const std::vector<Eigen::Isometry3d>& poses,
                                                   const Eigen::Vector3d& lever_arm);

/// Below this a session's inter-session loops are within what ICP loops scatter by on their own
/// (0.17–0.22 m at the median on `small` after a clean coarse solve).
constexpr double kMinLoopDisagreementM = 0.5;

/// The constant offset of session s's RTK: at each of its keyframes that an inter-session loop
/// ties to another session, its RTK mean minus where that loop puts it from the other session
/// (solved without s's RTK, so placed by its own RTK); the per-axis median over those loops.
Eigen::Vector3d rtkBias(const optim::Problem& p, const optim::StepResult& step, int s,
                        const std::vector<rtk::GpPrediction>& rtk);

/// Per session of the scene (indexed like `sessions`, empty for the others): which scans the
/// coarse graph holds independently of their odometry — a fixed RTK epoch it used, or an
/// accepted inter-session loop to a held scan of another session (followed transitively), the
/// loop holding the scans within half a keyframe interval of its keyframe.
std::vector<std::vector<bool>> heldScans(const std::vector<io::Session>& sessions,
                                         const RunResult& r, const SceneOutcome& scene,
                                         bool use_rtk);

/// The largest median inter-session loop error of a solved scene's sessions (those with at
/// least three such loops).
double worstLoopError(const std::vector<SessionConsistency>& stats);

}  // namespace umf::pipeline
