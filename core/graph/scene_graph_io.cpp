#include "graph/scene_graph_io.h"

#include <cmath>

#include "common/byte_codec.h"

namespace umf::graph {
namespace {

constexpr uint32_t kKeyframesMagic = 0x464b4d55;  // "UMKF"
constexpr uint32_t kLoopsMagic = 0x504c4d55;      // "UMLP"
constexpr uint32_t kVersion = 1;

void putPose(ByteWriter& w, const Eigen::Isometry3d& T) {
  w.putArray(T.matrix().data(), 16);
}
bool getPose(ByteReader& r, Eigen::Isometry3d& T) {
  Eigen::Matrix4d m;
  if (!r.getArray(m.data(), 16) || !m.allFinite()) return false;
  T.matrix() = m;
  return true;
}

template <class Vec>
void putPoints(ByteWriter& w, const std::vector<Vec>& points) {
  w.putArray(points.empty() ? nullptr : points.front().data(), 3 * points.size());
}
template <class Vec>
bool getPoints(ByteReader& r, std::vector<Vec>& points) {
  uint64_t floats = 0;
  if (!r.peekCount(floats, sizeof(float)) || floats % 3) return false;
  points.resize(size_t(floats / 3));
  if (!r.getArray(points.empty() ? nullptr : points.front().data(), size_t(floats))) return false;
  for (const auto& p : points)
    if (!p.allFinite()) return false;
  return true;
}

void putDescriptor(ByteWriter& w, const place::BtcDescriptor& d) {
  w.put<int32_t>(d.projection_planes);
  w.put<uint64_t>(d.planes.size());
  for (const auto& p : d.planes) {
    w.putArray(p.centre.data(), 3), w.putArray(p.normal.data(), 3);
    w.put<int32_t>(p.points);
  }
  w.put<uint64_t>(d.keypoints.size());
  for (const auto& k : d.keypoints) {
    w.putArray(k.position.data(), 3);
    w.put<uint64_t>(k.bits), w.put<int32_t>(k.summary), w.put<int32_t>(k.plane);
  }
  w.put<uint64_t>(d.triangles.size());
  for (const auto& t : d.triangles) {
    w.putArray(t.sides.data(), 3);
    for (int v : t.vertex) w.put<int32_t>(v);
  }
}

bool getDescriptor(ByteReader& r, place::BtcDescriptor& d) {
  int32_t planes_used = 0;
  uint64_t n = 0;
  if (!r.get(planes_used) || planes_used < 0 || !r.getCount(n, 44)) return false;
  d.projection_planes = planes_used;
  d.planes.resize(size_t(n));
  for (auto& p : d.planes) {
    int32_t points = 0;
    if (!r.getArray(p.centre.data(), 3) || !r.getArray(p.normal.data(), 3) || !r.get(points))
      return false;
    if (!p.centre.allFinite() || !p.normal.allFinite() || points < 0) return false;
    p.points = points;
  }
  if (!r.getCount(n, 36)) return false;
  d.keypoints.resize(size_t(n));
  for (auto& k : d.keypoints) {
    int32_t summary = 0, plane = 0;
    if (!r.getArray(k.position.data(), 3) || !r.get(k.bits) || !r.get(summary) || !r.get(plane))
      return false;
    if (!k.position.allFinite() || summary < 0 || plane < 0) return false;
    k.summary = summary, k.plane = plane;
  }
  if (!r.getCount(n, 32)) return false;
  d.triangles.resize(size_t(n));
  for (auto& t : d.triangles) {
    if (!r.getArray(t.sides.data(), 3) || !t.sides.allFinite()) return false;
    for (int& v : t.vertex) {
      int32_t index = 0;
      if (!r.get(index) || index < 0 || size_t(index) >= d.keypoints.size()) return false;
      v = index;
    }
  }
  return true;
}

bool finite(double v) {
  return std::isfinite(v);
}

void putTimings(ByteWriter& w, const StageTimings& timings) {
  w.put<uint64_t>(timings.size());
  for (const auto& t : timings) {
    w.putString(t.name), w.putString(t.unit);
    w.put(t.wall_s), w.put(t.cpu_s), w.put(t.items), w.put<uint8_t>(t.summed_over_threads);
  }
}

bool getTimings(ByteReader& r, StageTimings& timings) {
  uint64_t n = 0;
  if (!r.getCount(n, 41)) return false;
  timings.resize(size_t(n));
  for (auto& t : timings) {
    uint8_t summed = 0;
    if (!r.getString(t.name) || !r.getString(t.unit) || !r.get(t.wall_s) || !r.get(t.cpu_s) ||
        !r.get(t.items) || !r.get(summed))
      return false;
    t.summed_over_threads = summed != 0;
  }
  return true;
}

void putLoop(ByteWriter& w, const Loop& l) {
  w.put<uint64_t>(l.kf_a), w.put<uint64_t>(l.kf_b), w.put<uint64_t>(l.query_kf);
  w.put<int32_t>(l.session_a), w.put<int32_t>(l.session_b);
  w.put(l.time_a), w.put(l.time_b);
  w.put<uint8_t>(l.kind == LoopKind::Intra);
  for (bool b : {l.manual, l.rtk_proposed, l.forced, l.rtk_confirmed, l.verified, l.accepted})
    w.put<uint8_t>(b);
  w.put<int32_t>(l.votes), w.put<int32_t>(l.consistent_pairs);
  for (double v :
       {l.plane_overlap, l.icp_fitness, l.icp_rmse_m, l.icp_roughness_m, l.odometry_disagreement_m,
        l.tilt_deg, l.ransac_residual_m, l.local_disagreement_m, l.rtk_disagreement_m})
    w.put(v);
  putPose(w, l.T_a_b), putPose(w, l.T_a_b_guess);
  w.putArray(l.information.data(), 36);
  w.putString(l.verification_reason), w.putString(l.reason);
}

bool getLoop(ByteReader& r, Loop& l, size_t keyframe_count) {
  uint64_t a = 0, b = 0, q = 0;
  int32_t sa = 0, sb = 0;
  uint8_t intra = 0;
  if (!r.get(a) || !r.get(b) || !r.get(q) || !r.get(sa) || !r.get(sb)) return false;
  if (a >= keyframe_count || b >= keyframe_count || q >= keyframe_count || sa < 0 || sb < 0)
    return false;
  l.kf_a = size_t(a), l.kf_b = size_t(b), l.query_kf = size_t(q);
  l.session_a = sa, l.session_b = sb;
  if (!r.get(l.time_a) || !r.get(l.time_b) || !r.get(intra)) return false;
  l.kind = intra ? LoopKind::Intra : LoopKind::Inter;
  for (bool* flag :
       {&l.manual, &l.rtk_proposed, &l.forced, &l.rtk_confirmed, &l.verified, &l.accepted}) {
    uint8_t v = 0;
    if (!r.get(v)) return false;
    *flag = v != 0;
  }
  int32_t votes = 0, pairs = 0;
  if (!r.get(votes) || !r.get(pairs)) return false;
  l.votes = votes, l.consistent_pairs = pairs;
  for (double* v : {&l.plane_overlap, &l.icp_fitness, &l.icp_rmse_m, &l.icp_roughness_m,
                    &l.odometry_disagreement_m, &l.tilt_deg, &l.ransac_residual_m,
                    &l.local_disagreement_m, &l.rtk_disagreement_m})
    if (!r.get(*v) || !finite(*v)) return false;
  if (!getPose(r, l.T_a_b) || !getPose(r, l.T_a_b_guess)) return false;
  if (!r.getArray(l.information.data(), 36) || !l.information.allFinite()) return false;
  return r.getString(l.verification_reason) && r.getString(l.reason) && finite(l.time_a) &&
         finite(l.time_b);
}

}  // namespace

std::string encodeKeyframes(const KeyframeSet& set) {
  ByteWriter w;
  w.put(kKeyframesMagic), w.put(kVersion);
  w.put<uint64_t>(set.by_session.size());
  w.put<uint64_t>(set.keyframes.size());
  for (const auto& kf : set.keyframes) {
    w.put<int32_t>(kf.session), w.put<uint64_t>(kf.scan);
    w.put(kf.t_s), w.put(kf.path_m);
    putPose(w, kf.T_odom_body), putPose(w, kf.T_odom_submap);
    putPoints(w, kf.cloud);
    putDescriptor(w, kf.descriptor);
  }
  for (double v :
       {set.descriptor_ms_per_keyframe, set.load_s, set.read_s, set.submap_s, set.descriptor_s})
    w.put(v);
  w.put<uint64_t>(set.scans_read), w.put<uint64_t>(set.points_read);
  w.put<uint64_t>(set.warnings.size());
  for (const auto& text : set.warnings) w.putString(text);
  return w.bytes();
}

Expected<KeyframeSet> decodeKeyframes(const std::string& bytes, const std::string& source) {
  ByteReader r(bytes);
  auto damaged = [&](const std::string& what) {
    return fail(ErrorCode::BadValue, "not a readable keyframe file (" + what + ")", source);
  };
  uint32_t magic = 0, version = 0;
  if (!r.get(magic) || magic != kKeyframesMagic) return damaged("wrong magic number");
  if (!r.get(version) || version != kVersion) return damaged("unknown version");
  uint64_t sessions = 0, count = 0;
  if (!r.getCount(sessions, 0) || sessions > 100000 || !r.getCount(count, 100))
    return damaged("bad counts");
  KeyframeSet set;
  set.by_session.resize(size_t(sessions));
  set.keyframes.resize(size_t(count));
  for (size_t k = 0; k < set.keyframes.size(); ++k) {
    Keyframe& kf = set.keyframes[k];
    int32_t session = 0;
    uint64_t scan = 0;
    if (!r.get(session) || session < 0 || uint64_t(session) >= sessions || !r.get(scan))
      return damaged("keyframe " + std::to_string(k) + ": bad session");
    kf.session = session, kf.scan = size_t(scan);
    if (!r.get(kf.t_s) || !r.get(kf.path_m) || !finite(kf.t_s) || !finite(kf.path_m) ||
        !getPose(r, kf.T_odom_body) || !getPose(r, kf.T_odom_submap))
      return damaged("keyframe " + std::to_string(k) + ": bad pose");
    if (!getPoints(r, kf.cloud)) return damaged("keyframe " + std::to_string(k) + ": bad submap");
    if (!getDescriptor(r, kf.descriptor))
      return damaged("keyframe " + std::to_string(k) + ": bad descriptor");
    set.by_session[size_t(session)].push_back(k);
  }
  for (double* v : {&set.descriptor_ms_per_keyframe, &set.load_s, &set.read_s, &set.submap_s,
                    &set.descriptor_s})
    r.get(*v);
  uint64_t scans = 0, points = 0, warnings = 0;
  if (!r.get(scans) || !r.get(points) || !r.getCount(warnings, 8)) return damaged("truncated");
  set.scans_read = size_t(scans), set.points_read = size_t(points);
  set.warnings.resize(size_t(warnings));
  for (auto& text : set.warnings) r.getString(text);
  if (!r.atEnd()) return damaged(r.ok() ? "bytes after the end" : "truncated");
  return set;
}

std::string encodeLoops(const LoopDetection& d) {
  ByteWriter w;
  w.put(kLoopsMagic), w.put(kVersion);
  w.put<uint64_t>(d.loops.size());
  for (const auto& loop : d.loops) putLoop(w, loop);
  const auto& s = d.stats;
  for (size_t v : {s.queries, s.candidates, s.descriptor_verified, s.icp_verified, s.rtk_proposed})
    w.put<uint64_t>(v);
  for (double v : {s.retrieval_ms_per_query, s.verification_ms_per_candidate, s.icp_ms_per_loop})
    w.put(v);
  putTimings(w, d.timings);
  return w.bytes();
}

Expected<LoopDetection> decodeLoops(const std::string& bytes, size_t keyframe_count,
                                    const std::string& source) {
  ByteReader r(bytes);
  auto damaged = [&](const std::string& what) {
    return fail(ErrorCode::BadValue, "not a readable loop file (" + what + ")", source);
  };
  uint32_t magic = 0, version = 0;
  if (!r.get(magic) || magic != kLoopsMagic) return damaged("wrong magic number");
  if (!r.get(version) || version != kVersion) return damaged("unknown version");
  uint64_t n = 0;
  if (!r.getCount(n, 200)) return damaged("bad count");
  LoopDetection d;
  d.loops.resize(size_t(n));
  for (size_t k = 0; k < d.loops.size(); ++k)
    if (!getLoop(r, d.loops[k], keyframe_count))
      return damaged("loop " + std::to_string(k) + " is damaged or names a keyframe beyond " +
                     std::to_string(keyframe_count));
  auto& s = d.stats;
  for (size_t* v :
       {&s.queries, &s.candidates, &s.descriptor_verified, &s.icp_verified, &s.rtk_proposed}) {
    uint64_t value = 0;
    r.get(value);
    *v = size_t(value);
  }
  for (double* v :
       {&s.retrieval_ms_per_query, &s.verification_ms_per_candidate, &s.icp_ms_per_loop})
    r.get(*v);
  if (!getTimings(r, d.timings) || !r.atEnd()) return damaged("truncated");
  return d;
}

}  // namespace umf::graph
