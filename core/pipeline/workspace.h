#pragma once
// Opening a project for the workspace: its sessions imported, each session's RTK aligned
// (clock offset, GP, RTK-to-scene transform in its own odometry frame: the RTK-only
// georeference that the scene graph and the optimiser later refine) and a voxel-thinned
// preview cloud of all sessions in the project ENU frame. Bad sessions are reported and
// skipped; the rest still opens.
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/point_cloud.h"
#include "common/pose.h"
#include "common/progress.h"
#include "io/session.h"
#include "project/project.h"
#include "rtk/own_frames.h"

namespace umf::pipeline {

struct SessionSummary {
  std::string name, folder;
  int id = 0;
  size_t scans = 0, rtk_samples = 0;
  double duration_s = 0.0, length_m = 0.0;
  double fixed_share = 0.0, float_share = 0.0, single_share = 0.0;
  bool rtk_aligned = false;
  double time_offset_s = 0.0, time_offset_dtw_s = 0.0, rtk_rmse_m = 0.0;
  std::vector<std::string> warnings;
};

struct PreviewConfig {
  int scan_stride = 10;  ///< every n-th scan goes into the preview
  double voxel_m = 0.5;  ///< preview voxel
};

struct Workspace {
  std::string project_path;
  project::Project project;
  std::vector<io::Session> sessions;
  std::optional<io::Geodetic> origin;
  /// Each session's RTK in its own frame, with the project's RTK options (the run reuses it);
  /// `sessions` and `from_cache` have one entry per session.
  rtk::OwnFrameRtk own_rtk;
  std::vector<Trajectory> poses_enu;  ///< per session, RTK-only georeference (or odometry)
  std::vector<SessionSummary> summaries;
  PointCloud preview;               ///< all sessions, project ENU, session_id set
  std::vector<std::string> errors;  ///< sessions that could not be opened, and why
};

/// The folder of a project's result caches: `.umf-cache` beside the project file (empty for
/// an unsaved project: no cache).
std::string projectCacheDir(const std::string& project_path);

Expected<Workspace> openWorkspace(const std::string& project_path,
                                  const PreviewConfig& preview = {},
                                  ProgressSink& progress = nullProgress());

/// The same for a project held in memory (the GUI's edited project); `path` places its
/// relative files (the result cache).
Expected<Workspace> openWorkspace(const project::Project& project, const std::string& path,
                                  const PreviewConfig& preview = {},
                                  ProgressSink& progress = nullProgress());

/// Points of one session's scans placed with `poses`, voxel-thinned, with session ids.
PointCloud sessionPreview(const io::Session& session, const Trajectory& poses,
                          const PreviewConfig& config, ProgressSink& progress = nullProgress());

/// sessionPreview of every session (poses[s] for session s), the sessions on all cores; Cancel
/// leaves the previews cut short. Reports once, when all are done.
std::vector<PointCloud> sessionPreviews(const std::vector<io::Session>& sessions,
                                        const std::vector<Trajectory>& poses,
                                        const PreviewConfig& config,
                                        ProgressSink& progress = nullProgress());

/// Simulates the `demo` preset into `folder` (unless it is already there) and writes its
/// project file; returns the project file's path.
Expected<std::string> ensureDemoProject(const std::string& folder,
                                        ProgressSink& progress = nullProgress());

}  // namespace umf::pipeline
