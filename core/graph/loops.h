#pragma once
// Loop detection and verification over all keyframes of all sessions: BTC retrieval, BTC
// geometric verification, point-to-plane ICP between the two submaps, and for intra-session
// loops a distance-consistency check against odometry. Every loop keeps the score of every
// stage so that the GUI can show it and the user can overrule it.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/stage_timing.h"
#include "graph/keyframes.h"
#include "place/btc.h"
#include "place/icp.h"

namespace umf::graph {

enum class LoopKind { Intra, Inter };

struct Loop {
  size_t kf_a = 0, kf_b = 0;  ///< keyframe indices; a is the older (database) one
  /// The keyframe whose query found the loop (kf_a or kf_b): a pair found from both ends is
  /// kept once, the one with the larger plane overlap, on a tie the one found by kf_a.
  size_t query_kf = 0;
  int session_a = 0, session_b = 0;  ///< session indices
  double time_a = 0.0, time_b = 0.0;
  LoopKind kind = LoopKind::Inter;
  bool manual = false;        ///< added by the user
  bool rtk_proposed = false;  ///< proposed from the RTK placements, not by the descriptor
  bool forced = false;        ///< accepted by the user: RANSAC does not overrule it
  // Scores of every stage.
  int votes = 0, consistent_pairs = 0;
  double plane_overlap = 0.0, icp_fitness = 0.0, icp_rmse_m = 0.0;
  double icp_roughness_m = 0.0;  ///< the target submap's own roughness (IcpTarget::roughness)
  double odometry_disagreement_m = 0.0;  ///< intra loops: |loop − odometry| translation
  double tilt_deg = 0.0;  ///< angle between the two odometry frames' vertical the loop implies
  double ransac_residual_m = 0.0;     ///< inter loops: distance to the pair's transform
  double local_disagreement_m = 0.0;  ///< > 0: median disagreement with the loops beside it
  /// Inter loops: where the loop puts keyframe b against where the two sessions' own RTK
  /// puts it, m; negative when not checked (no RTK on either session).
  double rtk_disagreement_m = -1.0;
  bool rtk_confirmed = false;  ///< within the local gate of RTK fixed at both keyframes
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();        ///< body b in body a
  Eigen::Isometry3d T_a_b_guess = Eigen::Isometry3d::Identity();  ///< before ICP (descriptor)
  place::Matrix6d information = place::Matrix6d::Zero();  ///< of T_a_b, [translation; rotation]
  bool verified = false;            ///< passed ICP (and, intra, the odometry check)
  std::string verification_reason;  ///< why verification failed
  bool accepted = false;            ///< the final verdict (RANSAC, the user)
  std::string reason;               ///< why rejected, empty when accepted
};

struct LoopConfig {
  double intra_min_separation_s = 30.0;  ///< same-session keyframes closer in time are skipped
  int loops_per_query = 3;               ///< verified database frames kept per query
  place::IcpConfig icp;
  /// Where few surfaces are planar (forest), only the ground gives the ICP usable normals and
  /// true loops reach a fitness of 0.2–0.3. Such a loop is still verified when its RMSE
  /// passes and the descriptor's plane voxels agree strongly (share of plane voxels; false
  /// loops in that fitness band stay below 0.6: docs/benchmarks.md, "Why the defaults").
  double sparse_min_fitness = 0.2;
  double sparse_min_plane_overlap = 0.6;
  /// An RTK-proposed loop starts from, and is then gated against, the sessions' own RTK
  /// placement, so ICP only has to refine it: it is verified when its RMSE passes and this
  /// share of its points find the other submap. Strips flown 40–60 m apart share only part of
  /// their footprints (random-2026-23: true loops at a fitness of 0.14–0.19).
  double proposal_min_fitness = 0.12;
  double intra_tolerance_m = 3.0;      ///< odometry-consistency of intra loops: base …
  double intra_tolerance_rate = 0.02;  ///< … plus this share of the path between the keyframes
  /// Odometry aided by an IMU keeps every session's frame level, so a true loop turns one
  /// frame into the other about the vertical only. Loops tilting the frames more than this
  /// are rejected, degrees; 180 = off.
  double max_tilt_deg = 1.0;
};

struct LoopStatistics {
  size_t queries = 0, candidates = 0, descriptor_verified = 0, icp_verified = 0;
  size_t rtk_proposed = 0;  ///< loops proposed from the RTK placements (verified by ICP too)
  double retrieval_ms_per_query = 0.0, verification_ms_per_candidate = 0.0, icp_ms_per_loop = 0.0;
};

struct LoopDetection {
  std::vector<Loop> loops;  ///< every loop that reached ICP, accepted or not
  LoopStatistics stats;
  /// Database build, the retrieval loop (with its retrieval and descriptor-verification parts
  /// summed over threads) and the ICP verification.
  StageTimings timings;
};

/// A share of the queries, for the workflow's verify-loops steps (a cluster runs the parts
/// side by side): part `index` of `parts` queries every parts-th keyframe, from `index` on.
struct QuerySlice {
  int index = 0, parts = 1;
};

/// Retrieval against every keyframe, descriptor verification and ICP for the queries of
/// `slice` (all of them by default).
LoopDetection detectLoops(const KeyframeSet& keyframes, const place::BtcConfig& btc,
                          const LoopConfig& config, ProgressSink& progress = nullProgress(),
                          QuerySlice slice = {});

/// The slices' loops as detectLoops over all queries gives them: a pair that two slices found
/// is kept once (by Loop::query_kf's rule), statistics and timings summed.
LoopDetection mergeLoopSlices(std::vector<LoopDetection> slices);

/// ICP between two keyframes' submaps from a guess of T_bodyA_bodyB (manual loops, RTK
/// proposals, re-verification); fills the loop's ICP scores, transform and information.
/// `rtk_proposed` and `plane_overlap` are the loop's own (a re-verified loop is judged by the
/// rules that verified it).
Loop verifyLoop(const KeyframeSet& keyframes, size_t kf_a, size_t kf_b,
                const Eigen::Isometry3d& guess_T_a_b, const LoopConfig& config,
                bool rtk_proposed = false, double plane_overlap = 0.0);

}  // namespace umf::graph
