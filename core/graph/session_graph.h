#pragma once
// The session graph: sessions are nodes; a session pair is an edge when RANSAC over its
// verified inter-session loops finds a consistent session-level transform T_i←j. Loops that
// disagree with it stay in the list, rejected, with the reason. Connected components (BFS)
// are the scene graphs; each scene's root is its smallest session id, and every session's
// odometry frame is placed in the root frame along the BFS tree. A session that overlaps
// nothing is a scene of its own: a reported result, not an error.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "graph/keyframes.h"
#include "graph/loops.h"

namespace umf::graph {

struct SessionGraphConfig {
  double ransac_tolerance_m = 3.0;      ///< where two loops place a keyframe may differ by this …
  double ransac_tolerance_rate = 0.01;  ///< … plus this share of the path flown to both keyframes
  double ransac_rotation_deg = 5.0;
  /// Loops within this much path of each other (both sessions together) are neighbours …
  double local_window_m = 100.0;
  /// … and must agree within this (plus the rate above over their gap), m: about twice the
  /// 95th percentile of true loops' errors.
  double local_tolerance_m = 1.2;
  int min_pair_loops = 2;  ///< consistent loops a session pair needs to become an edge
  /// Intra-session loops must agree with the intra loops next to them; with this on, one
  /// that has none is dropped too: repeated structures (a factory's bays) give ICP minima one
  /// bay off that pass the odometry check.
  bool intra_need_neighbour = true;
  /// Inter loops must agree with the sessions' RTK-only placement (RtkPrior): where both
  /// keyframes have a local placement, the loop's translation within rtk_gate_local_m of
  /// theirs; else where the loop puts keyframe b within rtk_gate_m plus rtk_gate_rate of the
  /// path flown to both keyframes of where the session fits put it (to the odometry's drift:
  /// 8–12 m at airfield's true loops). A place that looks like another (airfield's hangars)
  /// is hundreds of metres off, and two such loops from neighbouring keyframes agree with
  /// each other under RANSAC.
  bool rtk_gate = true;
  /// The local placement is good to a few decimetres where RTK is fixed (airfield: a proposed
  /// loop's disagreement equals its true error to 0.3 m), so a loop farther off is the ICP's
  /// error (on flat ground ICP slides metres from a right guess). 1.5 m keeps a loop within
  /// bench-loops' definition of a true one (2 m of the truth).
  double rtk_gate_local_m = 1.5;
  double rtk_gate_m = 30.0;
  double rtk_gate_rate = 0.02;
  /// After the rigid BFS placement, a loop-only pose graph per scene bends the sessions onto
  /// each other where they meet (graph/root_frame.h); off: the rigid placement alone.
  bool refine_root_frame = true;
  int refine_iterations = 50;
  /// A loop the refined poses still miss by more than this is left out of the refinement
  /// (bench-loops' true loop: within 2 m of the truth).
  double refine_gate_m = 2.0;
};

/// The sessions' placement from their own RTK alone, the gate on inter loops: per session its
/// odometry frame in a common ENU frame (one fit over the flight), per keyframe its body there
/// (a fit over the scans around it). nullopt where there is no usable RTK; empty: no gate.
struct RtkPrior {
  std::vector<std::optional<Eigen::Isometry3d>> T_enu_odom;      ///< per session
  std::vector<std::optional<Eigen::Isometry3d>> T_enu_keyframe;  ///< per keyframe
  /// Per session: its RTK passed the self-check, so its placement may veto loops (a rejected
  /// session's still proposes them: ICP verifies a proposal, nothing verifies a veto). Empty:
  /// every session's does.
  std::vector<char> gates;
  bool gatesWith(int session) const {
    return gates.empty() || (size_t(session) < gates.size() && gates[size_t(session)]);
  }
};

/// A user's verdict on one loop (from the project file), matched by keyframe times.
struct LoopOverride {
  int session_a = 0, session_b = 0;  ///< session indices
  double time_a = 0.0, time_b = 0.0;
  bool accept = false;
};

struct SessionEdge {
  int a = 0, b = 0;  ///< session indices, a < b
  int loops_accepted = 0, loops_rejected = 0;
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  ///< odometry frame b in frame a
  bool connected = false;  ///< enough consistent loops to join the sessions
};

struct Scene {
  int id = 0;
  int root = 0;               ///< session index of the smallest session id
  std::vector<int> sessions;  ///< session indices, BFS order
  std::vector<int> parent;    ///< per entry of `sessions`: its BFS parent (-1 for the root)
};

struct SessionGraph {
  std::vector<SessionEdge> edges;
  std::vector<Scene> scenes;
  std::vector<int> scene_of_session;
  std::vector<Eigen::Isometry3d>
      T_root_odom;  ///< per session: its odometry frame in its root frame
  /// Per keyframe: its body in its scene's root frame after the loop-only pose graph; empty
  /// when that refinement is off (then T_root_odom · T_odom_body).
  std::vector<Eigen::Isometry3d> T_root_keyframe;
};

/// An inter loop against the sessions' RTK-only placement (SessionGraphConfig::rtk_gate).
/// disagreement_m < 0: not checked (an intra loop, a session without a gating placement).
struct RtkCheck {
  double disagreement_m = -1.0;
  double tolerance_m = 0.0;
  bool confirmed = false;  ///< both keyframes placed locally, and within the tolerance
  bool rejects() const { return disagreement_m > tolerance_m; }
};
RtkCheck checkAgainstRtk(const KeyframeSet& keyframes, const Loop& loop, const RtkPrior& rtk,
                         const SessionGraphConfig& config);

/// Applies the user's overrides, runs RANSAC per session pair (marking loops), then builds
/// the scenes. `session_ids` are the sessions' project ids (the root is the smallest).
SessionGraph buildSessionGraph(const KeyframeSet& keyframes, std::vector<Loop>& loops,
                               const std::vector<int>& session_ids,
                               const std::vector<LoopOverride>& overrides = {},
                               const SessionGraphConfig& config = {}, const RtkPrior& rtk = {});

}  // namespace umf::graph
