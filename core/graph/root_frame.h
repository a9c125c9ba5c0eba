#pragma once
// The non-rigid part of the root-frame initialisation. The BFS places each session's odometry
// frame rigidly, and a rigid transform cannot undo the odometry's drift: where two sessions
// meet they stay metres apart, the drift inside the overlap. A loop-only pose graph per scene
// (odometry between consecutive keyframes and the accepted loops, intra and inter, with the
// coarse stage's information matrices but no robust loss and no RTK) then bends the sessions
// onto each other where they meet, to decimetres (docs/benchmarks.md, "Why the defaults"). The root
// session's first keyframe is held, so the root frame stays the root session's odometry frame.
#include <Eigen/Geometry>
#include <vector>

#include "graph/keyframes.h"
#include "graph/loops.h"
#include "graph/session_graph.h"

namespace umf::graph {

struct RootFrameStatistics {
  size_t scenes_refined = 0, loops_used = 0;
  size_t loops_dropped = 0;  ///< accepted loops the pose graph could not fit within the gate
  int iterations = 0;
  double seconds = 0.0;
};

/// Per keyframe its body in its scene's root frame: rigid (T_root_odom · T_odom_body), then
/// moved by its scene's loop-only pose graph where the scene has accepted loops. A loop the
/// solution still misses by more than gate_m is left out of it (not rejected: the coarse
/// stage still weighs it).
std::vector<Eigen::Isometry3d> refineRootFrame(const KeyframeSet& keyframes,
                                               const std::vector<Loop>& loops,
                                               const SessionGraph& graph, int max_iterations,
                                               double gate_m = 2.0,
                                               RootFrameStatistics* statistics = nullptr);

}  // namespace umf::graph
