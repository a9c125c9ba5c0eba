#pragma once
// Stage 1 of the pipeline: keyframes and submaps, BTC loops verified by ICP, RANSAC per
// session pair, scene graphs and every session's odometry frame in its scene's root frame.
// Plain data in (sessions, parameters, the user's loop decisions), plain data out.
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "graph/keyframes.h"
#include "graph/loops.h"
#include "graph/root_frame.h"
#include "graph/session_graph.h"
#include "io/session.h"
#include "rtk/own_frames.h"
#include "rtk/time_alignment.h"

namespace umf::graph {

/// Beyond the paper: where the descriptor finds too few loops between two sessions (flat
/// fields and runways give BTC no keypoints), keyframes that the sessions' own RTK places
/// close together are proposed as loops, with the RTK placement as the ICP guess, and then
/// verified, checked and RANSAC-ed like any other loop.
struct RtkProposalConfig {
  bool enabled = true;
  /// A session pair with fewer verified inter loops than this (of those the RTK gate keeps)
  /// gets proposals.
  int below_loops = 4;
  double radius_m = 12.0;  ///< horizontal distance of the two keyframes' RTK positions
  /// A pair with no keyframes within radius_m gets its proposals from within this instead:
  /// parallel strips whose footprints overlap although their tracks are far apart.
  double wide_radius_m = 60.0;
  int per_pair = 24;             ///< at most this many, spread along the first session's flight
  double local_window_s = 10.0;  ///< RTK placement of a keyframe: rigid fit over ± this
};

struct SceneGraphConfig {
  KeyframeConfig keyframes;
  place::BtcConfig btc;
  LoopConfig loops;
  SessionGraphConfig graph;
  RtkProposalConfig proposals;
  /// How each session's own RTK is aligned for the RTK prior when no own-frame alignment is
  /// given to buildSceneGraph (the run gives its own, aligned with its RTK stage's options).
  rtk::TimeAlignmentConfig rtk_alignment;
};

struct SceneGraphResult {
  KeyframeSet keyframes;
  std::vector<Loop> loops;
  LoopStatistics stats;
  SessionGraph graph;
  double keyframes_s = 0.0, loops_s = 0.0;
  /// Every sub-stage's wall and CPU time with its items (keyframe pass, retrieval, ICP, the RTK
  /// prior, RANSAC, the root-frame refinement); reresolveSceneGraph replaces its own two.
  StageTimings timings;
  std::vector<std::string> warnings;  ///< e.g. sessions that overlap nothing
  RtkPrior rtk_prior;  ///< the sessions' RTK-only placement; empty when the gate is off

  RootFrameStatistics root_frame;  ///< the loop-only pose graph of the root-frame refinement

  /// Poses of session s in its scene's root frame: the keyframes' refined poses, the scans
  /// between them moved with them (blended by time); rigid where there is no refinement.
  Trajectory rootPoses(const io::Session& session, int s) const;
  /// Session s placed by its rigid BFS transform alone (T_root_odom).
  Trajectory rigidRootPoses(const io::Session& session, int s) const;
};

/// `own_rtk`: the sessions' RTK aligned in their own frames (rtk::alignOwnFrames) for the RTK
/// prior and proposals; when none is given (or it was aligned otherwise than
/// `config.rtk_alignment`), the scene graph aligns it itself.
Expected<SceneGraphResult> buildSceneGraph(const std::vector<io::Session>& sessions,
                                           const SceneGraphConfig& config = {},
                                           const std::vector<LoopOverride>& overrides = {},
                                           ProgressSink& progress = nullProgress(),
                                           const rtk::OwnFrameRtk* own_rtk = nullptr);

/// buildSceneGraph from keyframes and loops computed before (the workflow's prepare and
/// verify-loops steps): the RTK prior and its proposals, RANSAC, the scenes and the root-frame
/// refinement. The keyframes must be of `sessions` (checked: session count, scan indices).
Expected<SceneGraphResult> sceneGraphFrom(const std::vector<io::Session>& sessions,
                                          KeyframeSet keyframes, LoopDetection detection,
                                          const SceneGraphConfig& config = {},
                                          const std::vector<LoopOverride>& overrides = {},
                                          ProgressSink& progress = nullProgress(),
                                          const rtk::OwnFrameRtk* own_rtk = nullptr);

/// Keyframe pairs to propose as loops (RtkProposalConfig): for each session pair with fewer
/// than `below_loops` verified inter loops the RTK gate would keep, the nearest keyframe of the
/// second session to each of the first's that `placement` puts within radius_m (wide_radius_m
/// where none is), at most per_pair spread along the first session's flight.
std::vector<std::pair<size_t, size_t>> proposalPairs(const KeyframeSet& keyframes,
                                                     const std::vector<Loop>& loops,
                                                     const RtkPrior& placement,
                                                     const SceneGraphConfig& config);

/// Each session's odometry placed by its own-frame RTK (`own_rtk`, one per session): the whole
/// flight by one rigid fit, each keyframe by a fit over the scans within `local_window_s`. A
/// session whose RTK the self-check rejected is placed (for proposals) but does not gate.
RtkPrior rtkPlacements(const std::vector<io::Session>& sessions, const KeyframeSet& set,
                       double local_window_s, const std::vector<rtk::SessionRtkResult>& own_rtk);

/// Re-runs only RANSAC, the scenes and the root-frame refinement after a change of the
/// user's decisions.
void reresolveSceneGraph(SceneGraphResult& result, const std::vector<int>& session_ids,
                         const std::vector<LoopOverride>& overrides,
                         const SessionGraphConfig& config = {});

}  // namespace umf::graph
