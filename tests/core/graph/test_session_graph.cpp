// The session graph on hand-made keyframes and loops: RANSAC picks the session-pair transform
// and rejects the loop that disagrees; intra-session loops are checked against the loops next
// to them (a loop a factory bay off, an unconfirmed one); a session that overlaps nothing is a
// scene of its own; the root is the smallest session id.
#include <QtTest>

#include "graph/scene_graph.h"
#include "graph/session_graph.h"

using namespace umf;
using graph::Loop;
using graph::LoopKind;

namespace {

constexpr int kLine = 20;       // keyframes per flight line
constexpr double kStep = 10.0;  // m between keyframes

Eigen::Isometry3d poseAt(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 80.0);
  return T;
}

// Odometry frame of session 1 in session 0's (= the world here).
Eigen::Isometry3d trueT01() {
  Eigen::Isometry3d T = poseAt(100.0, -50.0, 0.5);
  T.translation().z() = 3.0;
  return T;
}

struct Scenario {
  graph::KeyframeSet set;
  std::vector<Eigen::Isometry3d> world;  // true body pose of every keyframe
  std::vector<Loop> loops;
};

void addKeyframe(Scenario& s, int session, const Eigen::Isometry3d& world,
                 const Eigen::Isometry3d& T_world_odom, double path_m) {
  graph::Keyframe kf;
  kf.session = session, kf.path_m = path_m, kf.t_s = path_m / 8.0;
  kf.T_odom_body = T_world_odom.inverse() * world;
  if (s.set.by_session.size() <= size_t(session)) s.set.by_session.resize(size_t(session) + 1);
  s.set.by_session[size_t(session)].push_back(s.set.keyframes.size());
  s.set.keyframes.push_back(kf), s.world.push_back(world);
}

Loop trueLoop(const Scenario& s, size_t a, size_t b) {
  Loop l;
  l.kf_a = a, l.kf_b = b;
  l.session_a = s.set.keyframes[a].session, l.session_b = s.set.keyframes[b].session;
  l.time_a = s.set.keyframes[a].t_s, l.time_b = s.set.keyframes[b].t_s;
  l.kind = l.session_a == l.session_b ? LoopKind::Intra : LoopKind::Inter;
  l.T_a_b = s.world[a].inverse() * s.world[b];
  l.information = place::Matrix6d::Identity() * 100.0;
  l.verified = l.accepted = true;
  return l;
}

// Session 0 flies out along y = 0 and back along y = 30 (keyframe i faces 39 − i across the
// strip); session 1 flies along y = 10 in its own, turned and shifted, odometry frame;
// session 2 is far away.
Scenario makeScenario() {
  Scenario s;
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 2 * kLine; ++i) {
    const bool out = i < kLine;
    const double x = kStep * (out ? i : 2 * kLine - 1 - i);
    addKeyframe(s, 0, poseAt(x, out ? 0.0 : 30.0, out ? 0.0 : M_PI), identity, kStep * i);
  }
  for (int i = 0; i < kLine; ++i)
    addKeyframe(s, 1, poseAt(kStep * i + 5.0, 10.0, 0.1), trueT01(), kStep * i);
  for (int i = 0; i < kLine; ++i)
    addKeyframe(s, 2, poseAt(5000.0 + kStep * i, 0.0, 0.0), poseAt(4000.0, 0, 0), kStep * i);
  const size_t s1 = 2 * kLine;  // session 1's first keyframe
  for (size_t i = 4; i < 10; ++i) s.loops.push_back(trueLoop(s, i, s1 + i));
  Loop wrong = trueLoop(s, 12, s1 + 12);  // a false inter loop, 10 m off
  wrong.T_a_b.translation() += Eigen::Vector3d(10.0, 0.0, 0.0);
  s.loops.push_back(wrong);
  for (size_t i = 2; i <= 6; ++i) s.loops.push_back(trueLoop(s, i, 2 * kLine - 1 - i));
  s.loops[s.loops.size() - 3].T_a_b.translation() += Eigen::Vector3d(6.0, 0.0, 0.0);  // (4, 35)
  s.loops.push_back(trueLoop(s, 15, 24));  // intra, far from the others along both flights
  return s;
}

// Two loops from neighbouring keyframes that place session 2 (4 km away) beside session 0, a
// place that looks like another: they agree with each other, so RANSAC alone joins them.
void addAliasedLoops(Scenario& s) {
  const size_t s2 = 3 * kLine;
  for (size_t i : {3u, 4u}) {
    Loop l = trueLoop(s, i, s2 + i);
    l.T_a_b = Eigen::Isometry3d::Identity();
    l.T_a_b.translation() = Eigen::Vector3d(0.0, 5.0, 0.0);
    s.loops.push_back(l);
  }
}

// Every keyframe placed where it is (the RTK-only placement, here exact); per session the
// odometry frame where it is.
graph::RtkPrior exactPrior(const Scenario& s) {
  graph::RtkPrior prior;
  for (const auto& w : s.world) prior.T_enu_keyframe.push_back(w);
  prior.T_enu_odom = {Eigen::Isometry3d::Identity(), trueT01(), poseAt(4000.0, 0, 0)};
  return prior;
}

// Sessions 0 and 1 of the scenario as flown (poses every 0.125 s between their keyframes) and
// their own-frame RTK: fixed predictions where the odometry is, in ENU = the world, session 1's
// `shifted_m` east (a wrong clock offset's placement).
struct FlownSessions {
  std::vector<io::Session> sessions;
  std::vector<rtk::SessionRtkResult> rtk;
};

FlownSessions flown(const Scenario& s, double shifted_m) {
  FlownSessions out;
  const std::vector<Eigen::Isometry3d> T_world_odom = {Eigen::Isometry3d::Identity(), trueT01(),
                                                       poseAt(4000.0, 0, 0)};
  for (size_t session = 0; session < s.set.by_session.size(); ++session) {
    io::Session flight;
    rtk::SessionRtkResult r;
    const auto& kfs = s.set.by_session[session];
    for (size_t k = 0; k + 1 < kfs.size(); ++k) {
      const auto &a = s.set.keyframes[kfs[k]], &b = s.set.keyframes[kfs[k + 1]];
      for (double t = a.t_s; t < b.t_s - 1e-9; t += 0.125) {
        const double w = (t - a.t_s) / (b.t_s - a.t_s);
        StampedPose p{t, a.T_odom_body};
        p.T_world_body.translation() =
            (1 - w) * a.T_odom_body.translation() + w * b.T_odom_body.translation();
        flight.poses.push_back(p);
        rtk::GpPrediction g;
        g.t_s = t, g.valid = true, g.fix = io::FixType::RtkFixed;
        g.mean = T_world_odom[session] * p.T_world_body.translation();
        if (session == 1) g.mean.x() += shifted_m;
        r.predictions.push_back(g);
      }
    }
    r.ok = session < 2;
    out.sessions.push_back(std::move(flight)), out.rtk.push_back(std::move(r));
  }
  return out;
}

const Loop& findLoop(const std::vector<Loop>& loops, size_t a, size_t b) {
  for (const auto& l : loops)
    if ((l.kf_a == a && l.kf_b == b) || (l.kf_a == b && l.kf_b == a)) return l;
  throw std::runtime_error("no such loop");
}

}  // namespace

class TestSessionGraph : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void ransacFindsThePairTransformAndRejectsTheFalseLoop() {
    auto s = makeScenario();
    const auto g = graph::buildSessionGraph(s.set, s.loops, {3, 1, 7});
    QCOMPARE(int(g.edges.size()), 1);
    const auto& edge = g.edges[0];
    QVERIFY(edge.connected);
    QCOMPARE(edge.loops_accepted, 6);
    QCOMPARE(edge.loops_rejected, 1);
    const Eigen::Isometry3d error = trueT01().inverse() * edge.T_a_b;
    QVERIFY2(error.translation().norm() < 1e-6,
             qPrintable(QString::number(error.translation().norm())));
    const Loop& wrong = findLoop(s.loops, 12, 2 * kLine + 12);
    QVERIFY(!wrong.accepted);
    QVERIFY2(wrong.reason.find("RANSAC") != std::string::npos, wrong.reason.c_str());
  }

  void intraLoopsAgreeWithTheirNeighbours() {
    auto s = makeScenario();
    graph::buildSessionGraph(s.set, s.loops, {3, 1, 7});
    for (size_t i : {2u, 3u, 5u, 6u}) QVERIFY(findLoop(s.loops, i, 2 * kLine - 1 - i).accepted);
    const Loop& bay_off = findLoop(s.loops, 4, 2 * kLine - 5);
    QVERIFY(!bay_off.accepted);
    QVERIFY2(bay_off.reason.find("next to it") != std::string::npos, bay_off.reason.c_str());
    QVERIFY(bay_off.local_disagreement_m > 5.0);
    const Loop& lone = findLoop(s.loops, 15, 24);
    QVERIFY(!lone.accepted);
    QVERIFY2(lone.reason.find("confirms") != std::string::npos, lone.reason.c_str());
    // With the neighbour rule off, the lone loop stays (it passed the odometry check).
    auto again = makeScenario();
    graph::SessionGraphConfig c;
    c.intra_need_neighbour = false;
    graph::buildSessionGraph(again.set, again.loops, {3, 1, 7}, {}, c);
    QVERIFY(findLoop(again.loops, 15, 24).accepted);
    QVERIFY(!findLoop(again.loops, 4, 2 * kLine - 5).accepted);
  }

  void aSessionThatOverlapsNothingIsItsOwnSceneAndTheRootIsTheSmallestId() {
    auto s = makeScenario();
    const auto g = graph::buildSessionGraph(s.set, s.loops, {3, 1, 7});
    QCOMPARE(int(g.scenes.size()), 2);
    QCOMPARE(g.scene_of_session[0], g.scene_of_session[1]);
    QVERIFY(g.scene_of_session[2] != g.scene_of_session[0]);
    const auto& joined = g.scenes[size_t(g.scene_of_session[0])];
    QCOMPARE(joined.root, 1);  // session index 1 has the smallest id
    QVERIFY(g.T_root_odom[1].isApprox(Eigen::Isometry3d::Identity()));
    const Eigen::Isometry3d error = g.T_root_odom[0] * trueT01();  // should be identity
    QVERIFY(error.translation().norm() < 1e-6);
    QCOMPARE(g.scenes[size_t(g.scene_of_session[2])].root, 2);
  }

  void theRtkPriorRejectsAnAliasedPlace() {
    auto without = makeScenario();
    addAliasedLoops(without);
    graph::SessionGraphConfig c;
    const auto joined = graph::buildSessionGraph(without.set, without.loops, {3, 1, 7}, {}, c);
    QCOMPARE(joined.scene_of_session[2], joined.scene_of_session[0]);  // RANSAC alone is fooled

    auto with = makeScenario();
    addAliasedLoops(with);
    const auto g =
        graph::buildSessionGraph(with.set, with.loops, {3, 1, 7}, {}, c, exactPrior(with));
    QVERIFY(g.scene_of_session[2] != g.scene_of_session[0]);
    const Loop& aliased = findLoop(with.loops, 3, 3 * kLine + 3);
    QVERIFY(!aliased.accepted);
    QVERIFY2(aliased.reason.find("RTK placement") != std::string::npos, aliased.reason.c_str());
    QVERIFY(aliased.rtk_disagreement_m > 3000.0);
    // The true loops agree with RTK to the metre and are confirmed by it.
    const Loop& good = findLoop(with.loops, 5, 2 * kLine + 5);
    QVERIFY(good.accepted && good.rtk_confirmed);
    QVERIFY(good.rtk_disagreement_m < 1e-6);
    // Without keyframe placements the whole-flight fit gates, with its looser tolerance.
    auto coarse = makeScenario();
    addAliasedLoops(coarse);
    auto prior = exactPrior(coarse);
    prior.T_enu_keyframe.clear();
    graph::buildSessionGraph(coarse.set, coarse.loops, {3, 1, 7}, {}, c, prior);
    QVERIFY(!findLoop(coarse.loops, 4, 3 * kLine + 4).accepted);
    QVERIFY(findLoop(coarse.loops, 5, 2 * kLine + 5).accepted);
  }

  // A session whose RTK places it 120 m off (island, seed 5: a wrong clock offset) has its
  // true loops thrown out by the RTK gate; once the self-check rejects that RTK, it still
  // places the session (for RTK-proposed loops) but vetoes nothing, and the loops join it.
  void rtkTheSelfCheckRejectedGatesNoLoop() {
    auto trusted = makeScenario();
    auto placed = flown(trusted, 120.0);
    graph::SessionGraphConfig c;
    auto prior = graph::rtkPlacements(placed.sessions, trusted.set, 5.0, placed.rtk);
    QVERIFY(prior.T_enu_odom[0] && prior.T_enu_odom[1] && !prior.T_enu_odom[2]);
    QVERIFY(prior.T_enu_keyframe[2 * kLine + 5].has_value());
    QVERIFY(prior.gatesWith(0) && prior.gatesWith(1) && !prior.gatesWith(2));
    auto g = graph::buildSessionGraph(trusted.set, trusted.loops, {3, 1, 7}, {}, c, prior);
    const Loop& thrown = findLoop(trusted.loops, 5, 2 * kLine + 5);
    QVERIFY(!thrown.accepted);
    QVERIFY2(thrown.reason.find("RTK placement") != std::string::npos, thrown.reason.c_str());
    QVERIFY(g.scene_of_session[1] != g.scene_of_session[0]);

    auto rejected = makeScenario();
    placed.rtk[1].rejected = true;
    prior = graph::rtkPlacements(placed.sessions, rejected.set, 5.0, placed.rtk);
    QVERIFY(prior.T_enu_odom[1] && prior.T_enu_keyframe[2 * kLine + 5]);
    QVERIFY(prior.gatesWith(0) && !prior.gatesWith(1));
    g = graph::buildSessionGraph(rejected.set, rejected.loops, {3, 1, 7}, {}, c, prior);
    const Loop& kept = findLoop(rejected.loops, 5, 2 * kLine + 5);
    QVERIFY2(kept.accepted, kept.reason.c_str());
    QCOMPARE(kept.rtk_disagreement_m, -1.0);  // not compared with the rejected placement
    QCOMPARE(g.scene_of_session[1], g.scene_of_session[0]);
  }

  void aUserAcceptedLoopBypassesTheChecks() {
    auto s = makeScenario();
    const Loop& lone = findLoop(s.loops, 15, 24);
    graph::LoopOverride keep{0, 0, lone.time_a, lone.time_b, true};
    graph::buildSessionGraph(s.set, s.loops, {3, 1, 7}, {keep});
    QVERIFY(findLoop(s.loops, 15, 24).accepted);
  }
};

QTEST_APPLESS_MAIN(TestSessionGraph)
#include "test_session_graph.moc"
