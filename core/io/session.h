#pragma once
// One flight session: its odometry poses, where each scan's PCD is, its RTK fixes and its
// metadata. Scans are not loaded here: loadScan() streams one at a time, so full-resolution
// scans are never all resident.
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/point_cloud.h"
#include "common/pose.h"
#include "io/rosbag.h"
#include "io/rtk.h"

namespace umf::io {

enum class ScanFrame { Body, Odometry };
enum class SessionLayout {
  SessionFolder,  ///< poses.txt + scans/ + rtk.csv|rtk.nmea + session.json (our contract)
  FastLivo2Log,   ///< Log/pcd/lidar_poses.txt + Log/pcd/<timestamp>.pcd
  Lamm,           ///< <seq>.txt + numbered PCDs (next to it or in <seq>/)
};

struct SessionInfo {
  std::string name;  ///< default: the folder name
  int id = 0;        ///< LAS point source id, 1..65535; 0: assigned by the project
  std::string lidar = "livox_avia";
  ScanFrame scan_frame = ScanFrame::Body;
  std::optional<Geodetic> enu_origin;
  bool allow_missing_scans = false;
  /// "rtk_time_base" (+ "gps_week" / "rtk_date"): what the RTK clock counts; unset: detected.
  std::optional<TimeBase> rtk_time_base;
};

struct ImportOptions {
  RtkSigmaTable sigma_table;
  /// FAST-LIVO2 pcd_save type: 0 = world-frame scans (converted to body), 1 = body frame.
  int fastlivo2_pcd_type = 0;
  /// rtk.bag: topics and the height reference (DJI: mean sea level plus a declared separation).
  RosbagRtkOptions rosbag;
};

struct Session {
  std::string folder;
  SessionLayout layout = SessionLayout::SessionFolder;
  SessionInfo info;
  Trajectory poses;                     ///< odometry frame, LiDAR clock
  std::vector<std::string> scan_paths;  ///< one per pose; empty string: no scan for that pose
  std::string rtk_path;                 ///< empty: no RTK file
  std::vector<RtkSample> rtk;           ///< GNSS clock, valid fixes only
  int rtk_bad_checksums = 0;
  TimeBase rtk_time_base;             ///< declared in session.json, else detected from the RTK file
  std::vector<std::string> warnings;  ///< shown to the user, e.g. "runs LiDAR-only"

  bool hasRtk() const { return !rtk.empty(); }
  size_t scanCount() const;
  double durationS() const { return poses.empty() ? 0.0 : poses.back().t_s - poses.front().t_s; }
};

/// A session name as a file name: '/', '\\', control characters and a leading '.' become '_',
/// bytes that are not UTF-8 become %XX; never empty, never "." or "..".
std::string safeFileName(const std::string& name);

/// Checks a set of sessions before they run together: the same folder twice or the same id twice
/// is an error; names that would become the same output file name get a "-<id>" suffix (with a
/// warning), so that no output overwrites another.
Expected<void> checkSessionSet(std::vector<Session>& sessions, std::vector<std::string>& warnings);

/// Detects the layout and imports a session folder; errors name the file and the line.
Expected<Session> loadSession(const std::string& folder, const ImportOptions& options = {});

/// The scan of pose `index`, always returned in the body frame.
Expected<PointCloud> loadScan(const Session& session, size_t index);

/// Writes session.json (the keys that differ from defaults are still written in full).
Expected<void> writeSessionInfo(const std::string& path, const SessionInfo& info);

}  // namespace umf::io

namespace umf::io {
/// The project ENU origin by default: the first RTK-fixed sample of the session with the
/// smallest id (the root); else that session's first sample of any fix; else its
/// session.json enu_origin; else nothing.
std::optional<Geodetic> defaultProjectOrigin(const std::vector<Session>& sessions);
}  // namespace umf::io
