#pragma once
// The map against surveyed checkpoints, as a survey engineer reports accuracy (ASPRS
// Positional Accuracy Standards for Digital Geospatial Data, Edition 2, 2023): per checkpoint
// the map's surface there, and over all checkpoints RMSE_V, RMSE_H, RMSE_3D, the mean errors
// and the counts, the checkpoints' own survey accuracy folded in as Edition 2 prescribes
// (RMSE_product = √(RMSE_data² + RMSE_checkpoints²)).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/pose.h"
#include "common/progress.h"
#include "io/checkpoints.h"
#include "io/geo.h"
#include "io/session.h"

namespace umf::eval {

struct CheckpointConfig {
  double ground_radius_m = 1.0;    ///< map points within this (horizontally) fit the ground plane
  double corner_radius_m = 4.0;    ///< roof points within this find a corner's two edges
  double vertical_window_m = 3.0;  ///< points farther above / below the checkpoint are ignored
  size_t min_points = 10;          ///< fewer: the checkpoint is not covered by the map
  size_t max_points = 4000;        ///< per checkpoint; later points are ignored
  size_t min_count = 30;           ///< ASPRS Edition 2: at least 30 checkpoints
  int scan_stride = 1;
};

struct CheckpointResidual {
  std::string id;
  io::CheckpointKind kind = io::CheckpointKind::Ground;
  Eigen::Vector3d enu = Eigen::Vector3d::Zero();  ///< the checkpoint, project ENU
  double sigma_h_m = 0.0, sigma_v_m = 0.0;
  size_t points = 0;                ///< map points used
  bool covered = false;             ///< enough map points around it for a surface
  double dz_m = 0.0;                ///< map surface height at the checkpoint − checkpoint height
  double surface_distance_m = 0.0;  ///< 3-D distance to the nearest map point
  bool horizontal = false;          ///< a corner whose two edges were found in the map
  Eigen::Vector2d dxy = Eigen::Vector2d::Zero();  ///< map corner − checkpoint (E, N)
};

struct AccuracyFigures {
  size_t count_v = 0, count_h = 0;  ///< checkpoints with a vertical / horizontal residual
  double mean_dz_m = 0.0, rmse_v_data_m = 0.0, rmse_v_checkpoints_m = 0.0, rmse_v_m = 0.0;
  Eigen::Vector2d mean_dxy = Eigen::Vector2d::Zero();
  double rmse_x_m = 0.0, rmse_y_m = 0.0, rmse_h_data_m = 0.0, rmse_h_checkpoints_m = 0.0,
         rmse_h_m = 0.0;
  double rmse_3d_m = 0.0;  ///< √(RMSE_H² + RMSE_V²) of the product figures, 0 without both
};

struct CheckpointWarning {
  std::string code;     ///< checkpoints_too_few, checkpoints_uncovered
  double figure = 0.0;  ///< checkpoints with a surface / checkpoints without one
  std::string message;
};

struct CheckpointReport {
  std::vector<CheckpointResidual> residuals;
  AccuracyFigures figures;
  std::vector<CheckpointWarning> warnings;
};

/// The checkpoints in the map made by `poses_enu` (per session, one pose per scan, project
/// ENU frame): the scans are streamed once and only points near a checkpoint are kept.
Expected<CheckpointReport> evaluateCheckpoints(const std::vector<io::Session>& sessions,
                                               const std::vector<Trajectory>& poses_enu,
                                               const std::vector<io::Checkpoint>& checkpoints,
                                               const io::EnuFrame& frame,
                                               const CheckpointConfig& config = {},
                                               ProgressSink& progress = nullProgress());

/// The residuals of checkpoints whose nearby map points are already gathered (per checkpoint,
/// project ENU): the part of evaluateCheckpoints after the scans were read.
CheckpointResidual checkpointResidual(const io::Checkpoint& checkpoint, const Eigen::Vector3d& enu,
                                      const std::vector<Eigen::Vector3d>& nearby,
                                      const CheckpointConfig& config);

/// Edition 2's figures over the covered residuals.
AccuracyFigures accuracyFigures(const std::vector<CheckpointResidual>& residuals);

}  // namespace umf::eval
