#pragma once
// The deliverable: every session's scans placed with its poses into one map, written
// streaming (one scan resident at a time) as LAS 1.4 and / or PLY, merged or per session, in
// UTM (the zone of the project ENU origin) or in the local project ENU frame.
#include <string>
#include <vector>

#include "common/error.h"
#include "common/pose.h"
#include "common/progress.h"
#include "export/crs_converter.h"
#include "io/geo.h"
#include "io/session.h"
#include "io/time_base.h"

namespace umf::exporter {

/// A share of the map on a fixed ground grid, for exporting one map as independent parts (a
/// cluster's array tasks): square cells of `cell_m` in the output CRS, each given to one of
/// `parts` parts by a hash of its column and row, so every part gets cells spread over the
/// whole survey. parts = 1: everything.
struct GroundTiles {
  double cell_m = 100.0;
  int part = 0, parts = 1;
  bool contains(const Eigen::Vector3d& xyz) const;
};

struct MapExportOptions {
  CrsChoice crs = CrsChoice::Utm;
  bool write_las = true;
  bool write_ply = true;
  bool per_session = false;  ///< one file per session instead of one merged file
  double min_range_m = 1.0;  ///< drop returns closer than this (the platform itself)
  int scan_stride = 1;       ///< export every n-th scan (1: all)
  GroundTiles tiles;         ///< only the points of one part (default: all)
};

/// The LAS time of a point taken at `t_odometry` in a session whose RTK clock runs
/// `time_offset_s` behind (t_rtk = t_odometry − offset) and counts in `base`: Adjusted Standard
/// GPS time when `adjusted`, else GPS seconds of the week; NaN when the base cannot tell.
double lasTimeOf(const io::TimeBase& base, double t_odometry, double time_offset_s, bool adjusted);

struct SessionMapInput {
  const io::Session* session = nullptr;
  Trajectory poses_enu;        ///< one pose per scan, project ENU frame
  double time_offset_s = 0.0;  ///< t_rtk + offset = t_odometry; GPS time = t_odom − offset
};

/// The inputs of sessions `which` (indices; empty: all): each with its poses (project ENU, one
/// per scan) and its RTK clock offset (0 where `time_offsets_s` has none).
std::vector<SessionMapInput> mapInputs(const std::vector<io::Session>& sessions,
                                       const std::vector<Trajectory>& poses_enu,
                                       const std::vector<double>& time_offsets_s,
                                       const std::vector<int>& which = {});

struct MapExportResult {
  std::vector<std::string> files;
  uint64_t points = 0;
  /// Points that could not be projected to the CRS or stored in the LAS coordinates (a wild
  /// return thousands of kilometres away): dropped and counted, not a failed export.
  uint64_t points_dropped = 0;
  /// Whether the LAS point times are Adjusted Standard GPS time (every session's RTK clock pins
  /// the absolute time) or GPS week time; `time_warnings` says what could not be converted.
  bool adjusted_standard_time = true;
  std::vector<std::string> time_warnings;
  /// Where the time went (seconds, one thread): reading scans, placing and projecting their
  /// points, encoding and writing each format.
  double read_s = 0.0, place_s = 0.0, las_s = 0.0, ply_s = 0.0;
  std::string crs_wkt;   ///< empty for local ENU
  std::string crs_name;  ///< "EPSG:32650" or "local ENU"
};

Expected<MapExportResult> exportMap(const std::vector<SessionMapInput>& inputs,
                                    const io::EnuFrame& project_frame,
                                    const MapExportOptions& options, const std::string& out_stem,
                                    ProgressSink& progress = nullProgress());

}  // namespace umf::exporter
