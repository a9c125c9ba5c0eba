#include "graph/keyframes.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <mutex>

#include "place/voxel_grid.h"

namespace umf::graph {

std::vector<size_t> selectKeyframes(const Trajectory& poses, const KeyframeConfig& c) {
  std::vector<size_t> out;
  if (poses.empty()) return out;
  out.push_back(0);
  const double max_angle = c.rotation_deg * 3.14159265358979323846 / 180.0;
  for (size_t i = 1; i < poses.size(); ++i) {
    const auto delta = poses[out.back()].T_world_body.inverse() * poses[i].T_world_body;
    if (delta.translation().norm() >= c.translation_m ||
        Eigen::AngleAxisd(delta.linear()).angle() >= max_angle)
      out.push_back(i);
  }
  return out;
}

Eigen::Isometry3d bodyTransform(const Keyframe& a, const Keyframe& b,
                                const Eigen::Isometry3d& T_sa_sb) {
  return a.T_odom_body.inverse() * a.T_odom_submap * T_sa_sb * b.T_odom_submap.inverse() *
         b.T_odom_body;
}

// The scans within `submap_half_path_m` of path at the session's typical spacing (the median
// step while moving), and enough for `submap_min_points` judged from the session's first
// readable scans. A window in scans alone made a 5 Hz survey's submaps twice as long, and twice
// as costly, as a 10 Hz one's.
long submapHalfScans(const io::Session& s, const KeyframeConfig& c) {
  std::vector<double> steps;
  for (size_t i = 1; i < s.poses.size(); ++i) {
    const double step =
        (s.poses[i].T_world_body.translation() - s.poses[i - 1].T_world_body.translation()).norm();
    if (step > 0.05) steps.push_back(step);  // not hovering
  }
  long by_path = c.submap_half_scans;
  if (!steps.empty()) {
    std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
    by_path = std::lround(c.submap_half_path_m / steps[steps.size() / 2]);
  }
  size_t points = 0, scans = 0;
  for (size_t i = 0; i < s.poses.size() && scans < 5; i += std::max<size_t>(1, s.poses.size() / 5))
    if (auto scan = io::loadScan(s, i)) points += scan->points.size(), ++scans;
  long by_points = 0;
  if (scans && points) {
    const double per_scan = double(points) / double(scans);
    by_points = long(std::ceil(double(c.submap_min_points) / (2.0 * per_scan)));
  }
  return std::clamp<long>(std::max(by_path, by_points), c.submap_half_scans,
                          c.submap_max_half_scans);
}

namespace {

struct SessionKeyframes {
  std::vector<Keyframe> keyframes;
  std::string error;
  double descriptor_s = 0.0, read_s = 0.0, submap_s = 0.0;
  size_t scans_read = 0, points_read = 0;
  std::vector<std::string> warnings;
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Where the submaps' scan windows start and end: the pass's segments run between consecutive
// boundaries, so each segment lies wholly inside or wholly outside every submap.
std::vector<long> segmentEnds(const std::vector<size_t>& chosen, long half, long n) {
  std::vector<long> ends;  // a segment ends before each of these scan indices
  for (size_t c : chosen) {
    ends.push_back(std::clamp(long(c) - half, 0L, n));
    ends.push_back(std::clamp(long(c) + half + 1, 0L, n));
  }
  ends.push_back(n);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  return ends;
}

// One pass over a session's scans. A scan lies in the submaps of the keyframes within ±N
// scans (about four on a survey); rather than adding its points to each of them, the points of
// a segment of scans go into one voxel grid in the odometry frame, kept sorted by voxel key
// once the segment is closed. A submap is finished as soon as its last segment is closed: its
// segments' sorted voxels are merged in a sequential pass each (the grid merged from them,
// without a lookup in a table larger than the cache), and the centroids taken into its frame.
SessionKeyframes sessionKeyframes(const io::Session& s, int session_index, const KeyframeConfig& c,
                                  const place::BtcConfig& btc, const std::atomic<bool>& cancelled,
                                  const std::function<void()>& scan_done) {
  SessionKeyframes out;
  const auto chosen = selectKeyframes(s.poses, c);
  std::vector<double> path(s.poses.size(), 0.0);
  for (size_t i = 1; i < s.poses.size(); ++i)
    path[i] =
        path[i - 1] +
        (s.poses[i].T_world_body.translation() - s.poses[i - 1].T_world_body.translation()).norm();
  const long n = long(s.poses.size()), half = submapHalfScans(s, c);
  const float voxel_m = float(c.descriptor_voxel_m);
  for (size_t k = 0; k < chosen.size(); ++k) {
    Keyframe kf;
    kf.session = session_index, kf.scan = chosen[k], kf.t_s = s.poses[chosen[k]].t_s;
    kf.path_m = path[chosen[k]];
    kf.T_odom_body = s.poses[chosen[k]].T_world_body;
    kf.T_odom_submap.translation() = kf.T_odom_body.translation();
    out.keyframes.push_back(std::move(kf));
  }
  // The closed segments some open submap still holds, oldest first, sorted by voxel key.
  struct Segment {
    long begin, end;  // scans [begin, end)
    place::SortedVoxels voxels;
  };
  std::deque<Segment> closed;
  size_t first_open = 0;  // keyframes before this one are finished
  auto finish = [&](size_t k) {
    const auto merge0 = std::chrono::steady_clock::now();
    const long from = long(chosen[k]) - half, to = long(chosen[k]) + half;
    std::vector<const place::SortedVoxels*> parts;
    for (const auto& segment : closed)
      if (from <= segment.begin && to >= segment.end - 1) parts.push_back(&segment.voxels);
    auto dense = place::mergedCentroids(parts, out.keyframes[k].T_odom_submap.translation());
    out.submap_s += secondsSince(merge0);
    const auto t0 = std::chrono::steady_clock::now();
    out.keyframes[k].descriptor = place::extractBtc(dense, btc);
    out.keyframes[k].cloud = place::voxelDownsample(dense, float(c.cloud_voxel_m));
    out.descriptor_s += secondsSince(t0);
  };
  const auto ends = segmentEnds(chosen, half, n);
  size_t next_end = 0;  // index into ends of the current segment's end
  long segment_begin = 0;
  place::VoxelAccumulator segment(voxel_m);
  // The segment [segment_begin, end) into every submap holding it, then the submaps it
  // completes finished.
  auto closeSegment = [&](long end) {
    const auto t0 = std::chrono::steady_clock::now();
    if (segment.voxels() > 0) closed.push_back({segment_begin, end, segment.sorted()});
    segment.clear();
    out.submap_s += secondsSince(t0);
    while (first_open < chosen.size() && long(chosen[first_open]) + half < end)
      finish(first_open++);
    // Submaps start in scan order: one that starts after a segment's first scan is the last
    // to need it.
    while (!closed.empty() &&
           (first_open == chosen.size() || long(chosen[first_open]) - half > closed.front().begin))
      closed.pop_front();
    segment_begin = end;
  };
  const float min_r2 = float(c.min_range_m * c.min_range_m);
  int missing = 0;
  std::vector<Eigen::Vector3f> placed;  // a scan's points in the odometry frame
  for (long i = 0; i < n && !cancelled.load(); ++i) {
    while (next_end < ends.size() && ends[next_end] <= i) {
      if (ends[next_end] > segment_begin) closeSegment(ends[next_end]);
      ++next_end;
    }
    // Every open submap's window reaches past i (its end is a segment end, and a submap is
    // finished at the first segment end past its window), so the first open one decides.
    const bool needed = first_open < chosen.size() && long(chosen[first_open]) - half <= i;
    scan_done();
    if (!needed) continue;
    const auto read0 = std::chrono::steady_clock::now();
    auto scan = io::loadScan(s, size_t(i));
    out.read_s += secondsSince(read0);
    if (!scan) {
      if (s.info.allow_missing_scans) {
        ++missing;
        continue;
      }
      out.error = scan.error().describe();
      return out;
    }
    ++out.scans_read, out.points_read += scan->points.size();
    const auto submap0 = std::chrono::steady_clock::now();
    const Eigen::Isometry3f T = s.poses[size_t(i)].T_world_body.cast<float>();
    placed.clear();
    for (const auto& p : scan->points)
      if (p.squaredNorm() >= min_r2) placed.push_back(T * p);
    segment.add(placed);
    out.submap_s += secondsSince(submap0);
  }
  if (!cancelled.load() && n > segment_begin) closeSegment(n);
  while (first_open < chosen.size() && !cancelled.load()) finish(first_open++);
  if (missing)
    out.warnings.push_back(s.info.name + ": " + std::to_string(missing) +
                           " scans missing, submaps built without them");
  return out;
}

}  // namespace

Expected<KeyframeSet> buildKeyframes(const std::vector<io::Session>& sessions,
                                     const KeyframeConfig& c, const place::BtcConfig& btc,
                                     ProgressSink& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<SessionKeyframes> per(sessions.size());
  size_t total_scans = 0;
  for (const auto& s : sessions) total_scans += s.poses.size();
  std::atomic<size_t> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex report_mutex;
  auto scan_done = [&] {
    // Polled after every scan (a few milliseconds each): Cancel stops within one scan.
    if (progress.cancelled()) cancelled.store(true);
    const size_t d = ++done;
    if (d % 50 == 0) {
      std::lock_guard lock(report_mutex);
      progress.report(double(d) / double(std::max<size_t>(1, total_scans)),
                      "keyframe submaps and descriptors");
    }
  };
  oneapi::tbb::parallel_for(size_t(0), sessions.size(), [&](size_t i) {
    per[i] = sessionKeyframes(sessions[i], int(i), c, btc, cancelled, scan_done);
  });
  if (cancelled.load()) return fail(ErrorCode::Cancelled, "keyframe extraction cancelled");
  KeyframeSet set;
  set.by_session.resize(sessions.size());
  double descriptor_s = 0.0;
  for (size_t i = 0; i < per.size(); ++i) {
    if (!per[i].error.empty()) return fail(ErrorCode::BadValue, per[i].error, sessions[i].folder);
    descriptor_s += per[i].descriptor_s;
    set.read_s += per[i].read_s, set.submap_s += per[i].submap_s;
    set.scans_read += per[i].scans_read, set.points_read += per[i].points_read;
    for (auto& w : per[i].warnings) set.warnings.push_back(w);
    for (auto& kf : per[i].keyframes) {
      set.by_session[i].push_back(set.keyframes.size());
      set.keyframes.push_back(std::move(kf));
    }
  }
  set.descriptor_s = descriptor_s;
  set.descriptor_ms_per_keyframe =
      set.keyframes.empty() ? 0.0 : 1000.0 * descriptor_s / double(set.keyframes.size());
  set.load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return set;
}

KeyframeSet joinKeyframeSets(std::vector<KeyframeSet> per_session) {
  KeyframeSet set;
  set.by_session.resize(per_session.size());
  for (size_t i = 0; i < per_session.size(); ++i) {
    auto& part = per_session[i];
    set.read_s += part.read_s, set.submap_s += part.submap_s, set.descriptor_s += part.descriptor_s;
    set.load_s = std::max(set.load_s, part.load_s);
    set.scans_read += part.scans_read, set.points_read += part.points_read;
    for (auto& w : part.warnings) set.warnings.push_back(std::move(w));
    for (auto& kf : part.keyframes) {
      kf.session = int(i);
      set.by_session[i].push_back(set.keyframes.size());
      set.keyframes.push_back(std::move(kf));
    }
  }
  set.descriptor_ms_per_keyframe =
      set.keyframes.empty() ? 0.0 : 1000.0 * set.descriptor_s / double(set.keyframes.size());
  return set;
}

}  // namespace umf::graph
