// The non-rigid root-frame refinement on hand-made keyframes: session 1's odometry turns a
// little too far at every step (its heading drifts), so no rigid transform of it meets session
// 0 along the whole overlap. The loop-only pose graph closes the offset where the sessions
// meet, keeps the root's first keyframe where it was, and leaves a scene without loops rigid.
#include <QtTest>

#include "graph/root_frame.h"

using namespace umf;

namespace {

constexpr int kKeyframes = 21;
constexpr double kStep = 10.0;          // m between keyframes
constexpr double kYawDriftRad = 0.002;  // session 1's heading error per step

Eigen::Isometry3d poseAt(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 90.0);
  return T;
}

Eigen::Isometry3d yaw(double rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

struct Scenario {
  graph::KeyframeSet set;
  std::vector<Eigen::Isometry3d> world;  // true body pose of every keyframe
  std::vector<graph::Loop> loops;
  graph::SessionGraph graph;
};

// Two sessions along the same line 6 m apart, session 1 with a drifting heading, placed in the
// root frame by the transform that is exact at its first keyframe.
Scenario twoDriftingSessions(int loop_every) {
  Scenario s;
  s.set.by_session.resize(2);
  for (int session = 0; session < 2; ++session) {
    Eigen::Isometry3d odometry = poseAt(0.0, 6.0 * session);
    for (int k = 0; k < kKeyframes; ++k) {
      const Eigen::Isometry3d truth = poseAt(kStep * k, 6.0 * session);
      if (k > 0) {
        const Eigen::Isometry3d step = poseAt(kStep * (k - 1), 0).inverse() * poseAt(kStep * k, 0);
        odometry = odometry * (session == 1 ? yaw(kYawDriftRad) * step : step);
      }
      graph::Keyframe kf;
      kf.session = session, kf.scan = size_t(k), kf.t_s = 2.0 * k, kf.path_m = kStep * k;
      kf.T_odom_body = odometry;
      s.set.by_session[size_t(session)].push_back(s.set.keyframes.size());
      s.set.keyframes.push_back(kf), s.world.push_back(truth);
    }
  }
  for (int k = 0; k < kKeyframes; k += loop_every) {
    graph::Loop l;
    l.kf_a = size_t(k), l.kf_b = size_t(kKeyframes + k);
    l.session_a = 0, l.session_b = 1, l.kind = graph::LoopKind::Inter;
    l.T_a_b = s.world[l.kf_a].inverse() * s.world[l.kf_b];
    l.information = place::Matrix6d::Identity() * 1e4;  // an ICP Hessian: σ of a centimetre
    l.verified = l.accepted = true;
    s.loops.push_back(l);
  }
  s.graph.scenes.push_back({0, 0, {0, 1}, {-1, 0}});
  s.graph.scene_of_session = {0, 0};
  s.graph.T_root_odom = {Eigen::Isometry3d::Identity(),
                         s.world[kKeyframes] * s.set.keyframes[kKeyframes].T_odom_body.inverse()};
  return s;
}

// Largest distance, over the loops, between where the poses put keyframe b relative to
// keyframe a and where the truth does: the sessions' mutual offset where they meet.
double worstOffset(const Scenario& s, const std::vector<Eigen::Isometry3d>& T_root_keyframe) {
  double worst = 0.0;
  for (const auto& l : s.loops) {
    const Eigen::Vector3d placed =
        (T_root_keyframe[l.kf_a].inverse() * T_root_keyframe[l.kf_b]).translation();
    worst = std::max(worst, (placed - l.T_a_b.translation()).norm());
  }
  return worst;
}

std::vector<Eigen::Isometry3d> rigidPlacement(const Scenario& s) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& kf : s.set.keyframes)
    out.push_back(s.graph.T_root_odom[size_t(kf.session)] * kf.T_odom_body);
  return out;
}

}  // namespace

class TestRootFrame : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void loopsCloseTheDriftWhereTheSessionsMeet() {
    const Scenario s = twoDriftingSessions(4);
    graph::RootFrameStatistics stats;
    const auto refined = graph::refineRootFrame(s.set, s.loops, s.graph, 50, 2.0, &stats);
    const double rigid_offset = worstOffset(s, rigidPlacement(s));
    const double refined_offset = worstOffset(s, refined);
    qInfo("mutual offset where the sessions meet: rigid %.3f m, refined %.3f m", rigid_offset,
          refined_offset);
    QVERIFY(rigid_offset > 3.0);     // the heading drift: metres at the far end
    QVERIFY(refined_offset < 0.05);  // centimetres: the loops' σ (ICP) against the drift
    QCOMPARE(stats.scenes_refined, size_t(1));
    QCOMPARE(stats.loops_used, s.loops.size());
    // The gauge: the root session's first keyframe does not move.
    QVERIFY(refined[0].isApprox(rigidPlacement(s)[0], 1e-9));
    // Which session drifted the loops cannot tell: both bend, session 0 by less (it has no
    // odometry error to spread, only session 1's share of the correction).
  }

  void aWrongLoopIsLeftOut() {
    Scenario s = twoDriftingSessions(2);
    graph::Loop wrong = s.loops[5];  // 20 m off: a place that looks like another
    wrong.kf_b += 2;
    s.loops.push_back(wrong);
    graph::RootFrameStatistics stats;
    const auto refined = graph::refineRootFrame(s.set, s.loops, s.graph, 50, 2.0, &stats);
    QCOMPARE(stats.loops_dropped, size_t(1));
    QCOMPARE(stats.loops_used, s.loops.size() - 1);
    s.loops.pop_back();
    const double offset = worstOffset(s, refined);
    qInfo("true loops' offset with one wrong loop among them: %.3f m", offset);
    QVERIFY(offset < 0.15);
  }

  void aSceneWithoutLoopsStaysRigid() {
    Scenario s = twoDriftingSessions(4);
    s.loops.clear();
    graph::RootFrameStatistics stats;
    const auto refined = graph::refineRootFrame(s.set, s.loops, s.graph, 50, 2.0, &stats);
    const auto rigid = rigidPlacement(s);
    QCOMPARE(stats.scenes_refined, size_t(0));
    for (size_t g = 0; g < rigid.size(); ++g) QVERIFY(refined[g].isApprox(rigid[g], 1e-12));
  }

  void rejectedLoopsDoNotBendTheSessions() {
    Scenario s = twoDriftingSessions(4);
    for (auto& l : s.loops) l.accepted = false;
    s.loops.front().accepted = true;  // one loop at the start, where the rigid fit is exact
    const auto refined = graph::refineRootFrame(s.set, s.loops, s.graph, 50);
    const auto rigid = rigidPlacement(s);
    // Nothing pulls the far end: it stays where the (drifting) odometry put it.
    const size_t last = s.set.keyframes.size() - 1;
    QVERIFY((refined[last].translation() - rigid[last].translation()).norm() < 0.05);
  }
};

QTEST_GUILESS_MAIN(TestRootFrame)
#include "test_root_frame.moc"
