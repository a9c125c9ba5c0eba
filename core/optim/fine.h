#pragma once
// The fine stage: a voxel plane map of the scene (root voxels split into octants up to
// `max_depth` times until their points are planar), neighbouring coplanar leaves merged by
// region growing into plane clusters (a merge only while the union is still a plane), each
// keyframe's points associated with the cluster of their voxel, and the frame-level plane factor
// r_k = RMSE of its point-to-plane distances over σ_k, solved jointly with the coarse graph's
// odometry, loop and RTK factors. Each iteration rebuilds the map with the updated poses and
// tightens the planarity test.
//
// The RTK factors are kept (the paper fixes the root's first pose instead): without them the
// plane factors alone would let the georeferenced scene slide along its dominant planes, and
// the deliverable must stay in the RTK frame. Without RTK, the first keyframe is held.
#include <vector>

#include "optim/pose_graph.h"

namespace umf::optim {

struct FineConfig {
  double root_voxel_m = 3.0;
  int max_depth = 2;  ///< octant subdivisions of a root voxel
  int min_points = 12;
  double planarity_start_m = 0.12;  ///< a voxel is a plane when sqrt(λ3) is below this …
  double planarity_end_m = 0.04;    ///< … tightened each iteration down to this
  double tighten = 0.7;
  double merge_normal_deg = 5.0, merge_distance_m = 0.15;  ///< region growing
  double association_m = 0.5;       ///< largest point-to-plane distance associated
  int map_points_per_frame = 3000;  ///< points of each keyframe in the plane map
  int factor_points_per_frame = 600;
  double sigma_floor_m = 0.02;
  double plane_huber = 2.0;  ///< in whitened units
  /// The frame factor r_k = RMSE_k / σ_k carries the information of one measurement per
  /// frame in the paper, which next to the RTK factors (millimetres per keyframe) moves
  /// nothing. Each plane cluster a frame touches constrains it on its own, so here its weight
  /// counts the clusters: r_k · sqrt(m_k) (evidence: docs/benchmarks.md, "Why the defaults").
  bool per_cluster = true;
  int max_iterations = 5;
  double convergence = 2e-3;  ///< relative change of the mean plane thickness
  int solver_iterations = 15;
  /// A step that thickens the map (mean plane thickness) by more than this share is dropped:
  /// a thicker map is a worse one, however small the step.
  double thicker_tolerance = 0.0;
  /// A step that thickens the map is retried at half its length this many times (each
  /// keyframe moved part of the way from its start to the solver's pose) before it is
  /// dropped: next to dense RTK the solver's step can overshoot the plane optimum a little.
  int backtrack_steps = 2;
  /// The RTK factors' fixed-solution correlation window in this stage (the coarse graph's is
  /// rtk_fixed_correlation_s): longer lets the planes, not RTK, set the sessions' relative
  /// alignment while RTK still holds the georeference; 5 s made the fine map worse, so it
  /// stays at one receiver epoch (docs/benchmarks.md, "Why the defaults").
  double rtk_fixed_correlation_s = 0.2;
};

/// One iteration at the given planarity threshold, from `poses`.
/// `graph`: the odometry, loop and RTK factors' weights (the coarse graph's factors stay).
StepResult fineIteration(const Problem& problem, const std::vector<Eigen::Isometry3d>& poses,
                         double planarity_m, const FineConfig& config, const CoarseConfig& graph,
                         ProgressSink& progress = nullProgress());

/// The fine stage one iteration at a time (for the GUI's step button): each step rebuilds the
/// plane map at the current planarity threshold, solves, judges the step on the map it
/// produces and tightens the threshold. A step that thickens the map by more than
/// `thicker_tolerance` is shortened (`backtrack_steps` halvings) and, if still thicker,
/// dropped (its result carries the previous poses), which ends the stage.
class FineStepper {
 public:
  FineStepper(const Problem& problem, std::vector<Eigen::Isometry3d> start, FineConfig config,
              CoarseConfig graph);
  /// Converged, the iteration budget spent, a step dropped or failed.
  bool done() const { return done_; }
  int iteration() const { return iteration_; }
  double planarity() const { return planarity_; }
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
  /// One iteration; a cancelled step leaves the stepper as it was (not done).
  StepResult step(ProgressSink& progress = nullProgress());

 private:
  const Problem* problem_;
  FineConfig config_;
  CoarseConfig graph_;
  std::vector<Eigen::Isometry3d> poses_;
  double planarity_ = 0.0, thickness_ = 0.0;
  int iteration_ = 0;
  bool done_ = false;
};

/// Iterations until convergence (FineStepper to its end); an iteration that makes the map thicker
/// is dropped and ends the stage (scenes with few planes then keep the coarse result).
std::vector<StepResult> optimizeFine(const Problem& problem,
                                     const std::vector<Eigen::Isometry3d>& start,
                                     const FineConfig& config, const CoarseConfig& graph,
                                     ProgressSink& progress = nullProgress());

/// Each keyframe `fraction` of the way from `from` to `to` (slerp, linear translation).
std::vector<Eigen::Isometry3d> interpolatePoses(const std::vector<Eigen::Isometry3d>& from,
                                                const std::vector<Eigen::Isometry3d>& to,
                                                double fraction);

/// Mean plane thickness of the map the poses give (the sharpness metric).
double planeMapThickness(const Problem& problem, const std::vector<Eigen::Isometry3d>& poses,
                         double planarity_m, const FineConfig& config, size_t* planes = nullptr);

}  // namespace umf::optim
