// The workflow's split of the scene graph: a session's keyframes and a slice of the loops
// survive their files bit for bit, a damaged file is refused by name (never a crash), and
// keyframes built session by session plus loops detected slice by slice are exactly what the
// whole pass gives.
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include "graph/keyframes.h"
#include "graph/loops.h"
#include "graph/scene_graph_io.h"
#include "io/session.h"
#include "place/voxel_grid.h"
#include "sim/presets.h"
#include "sim/survey.h"

using namespace umf;
using namespace umf::graph;

namespace {

Eigen::Isometry3d somePose(double k) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3 * k + 0.1, Eigen::Vector3d(0.1, 0.2, 1.0).normalized())
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.0 / 3.0 + k, -2.0 * k, M_PI);
  return T;
}

KeyframeSet syntheticKeyframes() {
  KeyframeSet set;
  set.by_session.resize(2);
  for (int k = 0; k < 5; ++k) {
    Keyframe kf;
    kf.session = k < 3 ? 0 : 1;
    kf.scan = size_t(10 * k), kf.t_s = 1e9 + k / 7.0, kf.path_m = 0.1 * k;
    kf.T_odom_body = somePose(k), kf.T_odom_submap.translation() = somePose(k).translation();
    for (int p = 0; p < 50 * k; ++p) kf.cloud.emplace_back(p / 3.0f, -p * 0.7f, 1e-3f * p);
    for (int v = 0; v < 4; ++v) {
      kf.descriptor.keypoints.push_back(
          {Eigen::Vector3f(v, v / 3.0f, 2.0f), 0x8000000000000001ull << v, v + 1, v % 2});
      kf.descriptor.planes.push_back({Eigen::Vector3f(v, 1, 2), Eigen::Vector3f(0, 0, 1), v * 7});
    }
    place::Triangle t;
    t.sides = Eigen::Vector3f(3.5f, 4.25f, 5.125f), t.vertex[0] = 0, t.vertex[1] = 2,
    t.vertex[2] = 3;
    kf.descriptor.triangles.assign(size_t(k), t);
    kf.descriptor.projection_planes = 2;
    set.by_session[size_t(kf.session)].push_back(set.keyframes.size());
    set.keyframes.push_back(std::move(kf));
  }
  set.read_s = 1.25, set.scans_read = 77, set.points_read = 123456;
  set.warnings = {"flight-02: 3 scans missing, submaps built without them"};
  return set;
}

LoopDetection syntheticLoops() {
  LoopDetection d;
  for (size_t k = 0; k < 3; ++k) {
    Loop l;
    l.kf_a = k, l.kf_b = k + 2, l.query_kf = k + 2, l.session_a = 0, l.session_b = 1;
    l.time_a = 12.5 + double(k), l.time_b = 1.0 / 3.0,
    l.kind = k ? LoopKind::Inter : LoopKind::Intra;
    l.votes = int(k) + 3, l.plane_overlap = 0.61, l.icp_fitness = 0.5, l.icp_rmse_m = 0.07;
    l.rtk_disagreement_m = -1.0, l.verified = l.accepted = k != 1;
    l.reason = k == 1 ? "ICP: fitness 0.12, RMSE 0.300 m" : "";
    l.T_a_b = somePose(double(k)), l.T_a_b_guess = somePose(double(k) + 0.01);
    l.information = Matrix6d::Identity() * (100.0 + double(k));
    l.information(0, 5) = l.information(5, 0) = 0.125;
    d.loops.push_back(l);
  }
  d.stats.queries = 5, d.stats.candidates = 40, d.stats.descriptor_verified = 3;
  d.stats.icp_verified = 2, d.stats.retrieval_ms_per_query = 1.5;
  d.timings.push_back({"scene_graph/retrieval", 2.0, 2.0, 5.0, "queries", true});
  return d;
}

// A simulated `small` survey of `count` sessions in `dir`, loaded; on failure empty, with
// `error` saying why.
std::vector<io::Session> simulatedSessions(const QTemporaryDir& dir, uint32_t seed, int count,
                                           std::string& error) {
  sim::SurveyOptions options;
  options.seed = seed, options.sessions = count, options.write_reference_map = false;
  auto survey = sim::simulateSurvey(*sim::preset("small"), options, dir.path().toStdString());
  if (!survey) return error = survey.error().describe(), std::vector<io::Session>{};
  std::vector<io::Session> sessions;
  for (const auto& s : survey->sessions) {
    auto session = io::loadSession(s.folder);
    if (!session) return error = session.error().describe(), std::vector<io::Session>{};
    sessions.push_back(std::move(*session));
  }
  return sessions;
}

void compareKeyframes(const KeyframeSet& a, const KeyframeSet& b) {
  QCOMPARE(a.keyframes.size(), b.keyframes.size());
  QCOMPARE(a.by_session, b.by_session);
  for (size_t k = 0; k < a.keyframes.size(); ++k) {
    const auto &x = a.keyframes[k], &y = b.keyframes[k];
    QCOMPARE(x.session, y.session);
    QCOMPARE(x.scan, y.scan);
    QCOMPARE(x.t_s, y.t_s);
    QCOMPARE(x.path_m, y.path_m);
    QVERIFY(x.T_odom_body.matrix() == y.T_odom_body.matrix());
    QVERIFY(x.T_odom_submap.matrix() == y.T_odom_submap.matrix());
    QVERIFY(x.cloud == y.cloud);
    const auto &dx = x.descriptor, &dy = y.descriptor;
    QCOMPARE(dx.projection_planes, dy.projection_planes);
    QCOMPARE(dx.planes.size(), dy.planes.size());
    for (size_t p = 0; p < dx.planes.size(); ++p) {
      QVERIFY(dx.planes[p].centre == dy.planes[p].centre);
      QVERIFY(dx.planes[p].normal == dy.planes[p].normal);
      QCOMPARE(dx.planes[p].points, dy.planes[p].points);
    }
    QCOMPARE(dx.keypoints.size(), dy.keypoints.size());
    for (size_t p = 0; p < dx.keypoints.size(); ++p) {
      QVERIFY(dx.keypoints[p].position == dy.keypoints[p].position);
      QCOMPARE(dx.keypoints[p].bits, dy.keypoints[p].bits);
      QCOMPARE(dx.keypoints[p].summary, dy.keypoints[p].summary);
      QCOMPARE(dx.keypoints[p].plane, dy.keypoints[p].plane);
    }
    QCOMPARE(dx.triangles.size(), dy.triangles.size());
    for (size_t t = 0; t < dx.triangles.size(); ++t) {
      QVERIFY(dx.triangles[t].sides == dy.triangles[t].sides);
      for (int v = 0; v < 3; ++v) QCOMPARE(dx.triangles[t].vertex[v], dy.triangles[t].vertex[v]);
    }
  }
  QCOMPARE(a.warnings, b.warnings);
}

void compareLoops(const std::vector<Loop>& a, const std::vector<Loop>& b) {
  QCOMPARE(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    const auto &x = a[k], &y = b[k];
    QCOMPARE(x.kf_a, y.kf_a);
    QCOMPARE(x.kf_b, y.kf_b);
    QCOMPARE(x.query_kf, y.query_kf);
    QCOMPARE(x.session_a, y.session_a);
    QCOMPARE(x.session_b, y.session_b);
    QCOMPARE(x.time_a, y.time_a);
    QVERIFY(x.kind == y.kind);
    QCOMPARE(x.votes, y.votes);
    QCOMPARE(x.consistent_pairs, y.consistent_pairs);
    QCOMPARE(x.plane_overlap, y.plane_overlap);
    QCOMPARE(x.icp_fitness, y.icp_fitness);
    QCOMPARE(x.icp_rmse_m, y.icp_rmse_m);
    QCOMPARE(x.tilt_deg, y.tilt_deg);
    QCOMPARE(x.rtk_disagreement_m, y.rtk_disagreement_m);
    QCOMPARE(x.verified, y.verified);
    QCOMPARE(x.accepted, y.accepted);
    QCOMPARE(x.reason, y.reason);
    QCOMPARE(x.verification_reason, y.verification_reason);
    QVERIFY(x.T_a_b.matrix() == y.T_a_b.matrix());
    QVERIFY(x.T_a_b_guess.matrix() == y.T_a_b_guess.matrix());
    QVERIFY(x.information == y.information);
  }
}

}  // namespace

class TestSceneGraphIo : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void keyframesAndLoopsSurviveTheirFilesExactly() {
    const auto set = syntheticKeyframes();
    auto back = decodeKeyframes(encodeKeyframes(set), "kf.bin");
    QVERIFY2(back.has_value(), back ? "" : back.error().describe().c_str());
    compareKeyframes(set, *back);
    QCOMPARE(back->points_read, set.points_read);
    QCOMPARE(back->read_s, set.read_s);

    const auto loops = syntheticLoops();
    auto loops_back = decodeLoops(encodeLoops(loops), set.keyframes.size(), "loops.bin");
    QVERIFY2(loops_back.has_value(), loops_back ? "" : loops_back.error().describe().c_str());
    compareLoops(loops.loops, loops_back->loops);
    QCOMPARE(loops_back->stats.candidates, size_t(40));
    QCOMPARE(loops_back->timings.size(), size_t(1));
    QCOMPARE(loops_back->timings[0].name, std::string("scene_graph/retrieval"));
  }

  // Every truncation, a foreign file and indices out of range: an error naming the file.
  void aDamagedFileIsAnErrorNamingIt() {
    const std::string kf = encodeKeyframes(syntheticKeyframes());
    const std::string lp = encodeLoops(syntheticLoops());
    for (size_t n = 0; n < kf.size(); n += 3) {
      auto r = decodeKeyframes(kf.substr(0, n), "cut.bin");
      QVERIFY2(!r.has_value(), qPrintable(QString::number(n)));
      QVERIFY(r.error().describe().find("cut.bin") != std::string::npos);
    }
    for (size_t n = 0; n < lp.size(); n += 2)
      QVERIFY(!decodeLoops(lp.substr(0, n), 5, "l").has_value());
    QVERIFY(!decodeKeyframes(lp, "swapped.bin").has_value());
    QVERIFY(!decodeKeyframes(kf + "x", "longer.bin").has_value());
    // The loops name keyframes up to 4: a set of 4 keyframes does not hold them.
    auto beyond = decodeLoops(lp, 4, "loops.bin");
    QVERIFY(!beyond.has_value());
    QVERIFY2(beyond.error().describe().find("beyond 4") != std::string::npos,
             beyond.error().describe().c_str());
    // A triangle naming a keypoint the descriptor does not have.
    auto set = syntheticKeyframes();
    set.keyframes[2].descriptor.triangles[0].vertex[1] = 9;
    auto bad = decodeKeyframes(encodeKeyframes(set), "vertex.bin");
    QVERIFY(!bad.has_value());
    QVERIFY2(bad.error().describe().find("keyframe 2: bad descriptor") != std::string::npos,
             bad.error().describe().c_str());
    // A non-finite pose.
    set = syntheticKeyframes();
    set.keyframes[1].T_odom_body.translation().x() = std::nan("");
    QVERIFY(!decodeKeyframes(encodeKeyframes(set), "nan.bin").has_value());
  }

  // The fuzz target's seeds (tests/fuzz/corpus/step_cache) are valid files of this version.
  void theFuzzSeedsAreReadable() {
    for (const char* name : {"keyframes", "loops"}) {
      QFile file(QStringLiteral(UMF_SOURCE_DIR "/tests/fuzz/corpus/step_cache/") +
                 QLatin1String(name));
      QVERIFY(file.open(QIODevice::ReadOnly));
      const QByteArray bytes = file.readAll();
      const std::string body(bytes.constData() + 1, size_t(bytes.size() - 1));
      if (bytes[0] == 0) {
        auto set = decodeKeyframes(body, name);
        QVERIFY2(set.has_value(), set ? "" : set.error().describe().c_str());
        QCOMPARE(set->keyframes.size(), size_t(2));
        QCOMPARE(set->keyframes[1].descriptor.triangles.size(), size_t(1));
      } else {
        auto loops = decodeLoops(body, 64, name);
        QVERIFY2(loops.has_value(), loops ? "" : loops.error().describe().c_str());
        QCOMPARE(loops->loops.size(), size_t(1));
        QVERIFY(loops->loops[0].accepted);
      }
    }
  }

  // The keyframe pass adds each segment of scans once and merges it into the submaps holding
  // it: every submap must still hold exactly the scans of its window, ±N around its keyframe.
  void submapsHoldTheScansOfTheirWindows() {
    QTemporaryDir dir;
    std::string error;
    const auto sessions = simulatedSessions(dir, 7, 1, error);
    QVERIFY2(error.empty(), error.c_str());
    const io::Session* session = &sessions.front();
    const KeyframeConfig kc;
    auto set = buildKeyframes({*session}, kc, place::BtcConfig{});
    QVERIFY(set.has_value() && set->keyframes.size() > 4);
    const long half = submapHalfScans(*session, kc), n = long(session->poses.size());
    QVERIFY(half >= kc.submap_half_scans && half <= kc.submap_max_half_scans);
    const float min_r2 = float(kc.min_range_m * kc.min_range_m);
    // First, middle and last keyframes: clipped windows at both ends and a whole one.
    for (size_t k : {size_t(0), set->keyframes.size() / 2, set->keyframes.size() - 1}) {
      const Keyframe& kf = set->keyframes[k];
      place::VoxelAccumulator direct(float(kc.descriptor_voxel_m));
      for (long i = std::max(0L, long(kf.scan) - half); i <= std::min(n - 1, long(kf.scan) + half);
           ++i) {
        auto scan = io::loadScan(*session, size_t(i));
        QVERIFY(scan.has_value());
        const Eigen::Isometry3f T = session->poses[size_t(i)].T_world_body.cast<float>();
        for (const auto& p : scan->points)
          if (p.squaredNorm() >= min_r2) direct.add(T * p);
      }
      const auto dense = direct.centroids(kf.T_odom_submap.translation());
      const auto cloud = place::voxelDownsample(dense, float(kc.cloud_voxel_m));
      QCOMPARE(kf.cloud.size(), cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) QVERIFY((kf.cloud[i] - cloud[i]).norm() < 1e-3f);
    }
  }

  // Session by session and slice by slice, through the files: the whole pass, exactly.
  void slicesGiveTheWholePass() {
    QTemporaryDir dir;
    std::string error;
    const auto sessions = simulatedSessions(dir, 5, 3, error);
    QVERIFY2(error.empty(), error.c_str());
    const KeyframeConfig kc;
    const place::BtcConfig btc;
    const LoopConfig lc;
    auto whole = buildKeyframes(sessions, kc, btc);
    QVERIFY(whole.has_value());
    std::vector<KeyframeSet> per_session;
    for (const auto& s : sessions) {
      auto one = buildKeyframes({s}, kc, btc);
      QVERIFY(one.has_value());
      auto back = decodeKeyframes(encodeKeyframes(*one), s.info.name);
      QVERIFY2(back.has_value(), back ? "" : back.error().describe().c_str());
      per_session.push_back(std::move(*back));
    }
    const auto joined = joinKeyframeSets(std::move(per_session));
    compareKeyframes(*whole, joined);

    const auto all = detectLoops(*whole, btc, lc);
    QVERIFY2(all.loops.size() >= 20, qPrintable(QString::number(all.loops.size())));
    std::vector<LoopDetection> slices;
    for (int p = 0; p < 3; ++p) {
      auto slice = detectLoops(joined, btc, lc, nullProgress(), {p, 3});
      QVERIFY(slice.stats.queries > 0 && slice.stats.queries < all.stats.queries);
      auto back = decodeLoops(encodeLoops(slice), joined.keyframes.size(), "slice");
      QVERIFY(back.has_value());
      slices.push_back(std::move(*back));
    }
    const auto merged = mergeLoopSlices(std::move(slices));
    compareLoops(all.loops, merged.loops);
    QCOMPARE(merged.stats.queries, all.stats.queries);
    QCOMPARE(merged.stats.candidates, all.stats.candidates);
    QCOMPARE(merged.stats.icp_verified, all.stats.icp_verified);
    QVERIFY(merged.stats.icp_verified > 10);
  }
};

QTEST_APPLESS_MAIN(TestSceneGraphIo)
#include "test_scene_graph_io.moc"
