#pragma once
// Keyframes of every session and their local submaps: a keyframe where the odometry has
// moved or turned enough since the last one; its submap accumulates the ±N neighbouring scans
// in the session's odometry frame (gravity-aligned), shifted to the keyframe position (the
// submap frame S: odometry axes, origin at the keyframe), and is kept voxel-thinned for ICP
// and the plane map. The BTC descriptor is extracted from the denser accumulation on the fly.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "io/session.h"
#include "place/btc.h"

namespace umf::graph {

struct KeyframeConfig {
  double translation_m = 10.0;  ///< a new keyframe after this much travel …
  double rotation_deg = 20.0;   ///< … or this much rotation
  /// A submap spans the scans within this much flown path on each side of its keyframe (at the
  /// session's typical scan spacing: ±20 scans of a 10 Hz sensor at 10 m/s, ±10 at 5 Hz) …
  double submap_half_path_m = 20.0;
  int submap_half_scans = 5;  ///< … and at least this many scans on each side …
  /// … and more on sparse sensors, until a submap holds about this many returns: BTC keypoints
  /// are repeatable only on dense submaps (on the 4 k-point scans of `small`, ±31 scans
  /// found 5× the loops of ±20).
  size_t submap_min_points = 250'000;
  int submap_max_half_scans = 60;
  double descriptor_voxel_m = 0.25;  ///< accumulation voxel the descriptor reads
  double cloud_voxel_m = 0.75;       ///< voxel of the kept submap (ICP, plane map)
  double min_range_m = 1.0;          ///< returns closer than this are the platform itself
};

struct Keyframe {
  int session = 0;      ///< index into the session list
  size_t scan = 0;      ///< pose index in its session
  double t_s = 0.0;     ///< odometry clock
  double path_m = 0.0;  ///< distance flown since the session's first pose
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_submap = Eigen::Isometry3d::Identity();  ///< translation only
  std::vector<Eigen::Vector3f> cloud;  ///< submap points in the submap frame
  /// Empty once a pipeline run's scene graph is resolved (StagedRun drops it: nothing later
  /// reads it).
  place::BtcDescriptor descriptor;
};

struct KeyframeSet {
  std::vector<Keyframe> keyframes;              ///< session by session, in time order
  std::vector<std::vector<size_t>> by_session;  ///< keyframe indices of each session
  double descriptor_ms_per_keyframe = 0.0, load_s = 0.0;
  /// The pass's parts, each summed over the sessions' threads: reading scans, adding them to
  /// the submaps' voxel grids, the descriptors and downsampled clouds of finished submaps.
  double read_s = 0.0, submap_s = 0.0, descriptor_s = 0.0;
  size_t scans_read = 0, points_read = 0;
  std::vector<std::string> warnings;
};

/// Pose indices chosen as keyframes.
std::vector<size_t> selectKeyframes(const Trajectory& poses, const KeyframeConfig& config);

/// Scans on each side of a keyframe that its submap holds: those within the configured path
/// at the session's typical spacing, more on sparse sensors (see KeyframeConfig).
long submapHalfScans(const io::Session& session, const KeyframeConfig& config);

/// Builds every session's keyframes (sessions in parallel); an unreadable scan is an error
/// naming the file, unless the session allows missing scans.
Expected<KeyframeSet> buildKeyframes(const std::vector<io::Session>& sessions,
                                     const KeyframeConfig& config, const place::BtcConfig& btc,
                                     ProgressSink& progress = nullProgress());

/// Sessions' keyframes built one by one (buildKeyframes of a single session, the workflow's
/// prepare steps) as buildKeyframes of all of them gives them: session i of the result is
/// `per_session[i]`'s only session.
KeyframeSet joinKeyframeSets(std::vector<KeyframeSet> per_session);

/// T_bodyA_bodyB from the submap-frame transform T_submapA_submapB.
Eigen::Isometry3d bodyTransform(const Keyframe& a, const Keyframe& b,
                                const Eigen::Isometry3d& T_sa_sb);

}  // namespace umf::graph
