#pragma once
// The multi-session survey simulator: flies each session over the scene, casts the Livox
// pattern, corrupts the trajectory the way LIO drifts, simulates the RTK receiver on its own
// clock, and writes everything in the session-folder format plus ground_truth/.
#include <string>
#include <vector>

#include "common/error.h"
#include "common/pose.h"
#include "common/progress.h"
#include "sim/presets.h"

namespace umf::sim {

struct SurveyOptions {
  uint32_t seed = 1;
  int sessions = 0;                ///< 0: the preset's count
  double reference_voxel_m = 0.2;  ///< voxel of the noise-free reference map
  bool write_reference_map = true;
};

struct SimulatedSession {
  std::string name;
  std::string folder;
  int id = 0;
  size_t scans = 0, points = 0, rtk_samples = 0;
  double path_length_m = 0.0;
  double rtk_time_offset_s = 0.0;  ///< truth: t_rtk + offset = t_odometry
  double raw_ate_m = 0.0;          ///< odometry vs truth, start poses aligned (drift only)
  double raw_ate_max_m = 0.0;
};

struct SurveyResult {
  std::vector<SimulatedSession> sessions;
  /// <out>/checkpoints.csv (as surveyed, with its error) beside checkpoints_truth.csv.
  std::string checkpoints_file;
  size_t checkpoints = 0;
  double seconds = 0.0;
};

Expected<SurveyResult> simulateSurvey(const Preset& preset, const SurveyOptions& options,
                                      const std::string& out_dir,
                                      ProgressSink& progress = nullProgress());

/// The true trajectory corrupted like LIO odometry drift, expressed in the odometry frame
/// (gravity-aligned, origin and heading of the first pose). Deterministic for a seed.
Trajectory driftOdometry(const Trajectory& truth, const DriftConfig& drift, uint32_t seed);

}  // namespace umf::sim
