// RTK-proposed loops: which keyframe pairs are proposed (a pair held only by loops the RTK gate
// rejects still gets proposals; strips flown far apart get them from the wide radius), and
// how ICP verifies a proposal whose submaps share only part of their footprints.
#include <QtTest>

#include "graph/loops.h"
#include "graph/scene_graph.h"
#include "graph/session_graph.h"

using namespace umf;
using graph::Loop;
using graph::LoopKind;

namespace {

constexpr int kLine = 20;       // keyframes per strip
constexpr double kStep = 10.0;  // m between keyframes

Eigen::Isometry3d at(double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 80.0);
  return T;
}

// Session s flies one strip along x at y = strip_y[s]; every odometry frame is the world, and
// the RTK prior places every keyframe exactly.
struct Strips {
  graph::KeyframeSet set;
  graph::RtkPrior prior;
};

Strips strips(const std::vector<double>& strip_y) {
  Strips out;
  out.set.by_session.resize(strip_y.size());
  for (size_t s = 0; s < strip_y.size(); ++s) {
    out.prior.T_enu_odom.push_back(Eigen::Isometry3d::Identity());
    for (int i = 0; i < kLine; ++i) {
      graph::Keyframe kf;
      kf.session = int(s), kf.path_m = kStep * i, kf.t_s = i;
      kf.T_odom_body = at(kStep * i, strip_y[s]);
      out.set.by_session[s].push_back(out.set.keyframes.size());
      out.set.keyframes.push_back(kf);
      out.prior.T_enu_keyframe.push_back(kf.T_odom_body);
    }
  }
  return out;
}

// A verified inter loop from keyframe a to b, `off_m` east of where they truly are.
Loop loopBetween(const graph::KeyframeSet& set, size_t a, size_t b, double off_m) {
  Loop l;
  l.kf_a = a, l.kf_b = b, l.kind = LoopKind::Inter;
  l.session_a = set.keyframes[a].session, l.session_b = set.keyframes[b].session;
  l.T_a_b = set.keyframes[a].T_odom_body.inverse() * set.keyframes[b].T_odom_body;
  l.T_a_b.translation().x() += off_m;
  l.verified = l.accepted = true;
  return l;
}

size_t proposedBetween(const std::vector<std::pair<size_t, size_t>>& pairs,
                       const graph::KeyframeSet& set, int s, int t) {
  size_t n = 0;
  for (const auto& [a, b] : pairs) {
    const int sa = set.keyframes[a].session, sb = set.keyframes[b].session;
    n += (sa == s && sb == t) || (sa == t && sb == s);
  }
  return n;
}

// Ground every 0.5 m and walls every 20 m across x (their normals hold the ICP along x), with
// a wall along x at y = 40 (holding it along y), over x in [x0, x0 + 100].
std::vector<Eigen::Vector3f> groundAndWalls(float x0) {
  std::vector<Eigen::Vector3f> points;
  for (float x = x0; x < x0 + 100.0f; x += 0.5f)
    for (float y = 0.0f; y < 60.0f; y += 0.5f) points.emplace_back(x, y, 0.0f);
  for (float x = std::ceil((x0 - 5.0f) / 20.0f) * 20.0f + 5.0f; x < x0 + 100.0f; x += 20.0f)
    for (float y = 10.0f; y < 50.0f; y += 0.5f)
      for (float z = 0.5f; z < 6.0f; z += 0.5f) points.emplace_back(x, y, z);
  for (float x = x0; x < x0 + 100.0f; x += 0.5f)
    for (float z = 0.5f; z < 4.0f; z += 0.5f) points.emplace_back(x, 40.0f, z);
  return points;
}

}  // namespace

class TestRtkProposals : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  // random-2026-26 (a forest): ICP verified 21 loops between the two sessions, 19 of them
  // 34–252 m from where RTK puts them, and they kept the pair from proposals.
  void loopsTheRtkGateRejectsDoNotHoldAPair() {
    auto s = strips({0.0, 8.0});
    std::vector<Loop> aliased;
    for (size_t i = 2; i < 8; ++i) aliased.push_back(loopBetween(s.set, i, kLine + i + 5, 200.0));
    graph::SceneGraphConfig c;
    const auto pairs = graph::proposalPairs(s.set, aliased, s.prior, c);
    QCOMPARE(proposedBetween(pairs, s.set, 0, 1), size_t(std::min(c.proposals.per_pair, kLine)));
    for (const auto& [a, b] : pairs) QCOMPARE(b, a + kLine);  // the keyframe across the strip

    // Loops that agree with RTK hold the pair: nothing is proposed.
    std::vector<Loop> right;
    for (size_t i = 2; i < 8; ++i) right.push_back(loopBetween(s.set, i, kLine + i, 0.3));
    QCOMPARE(graph::proposalPairs(s.set, right, s.prior, c).size(), size_t(0));
    // With the gate off, the aliased loops hold it as they did before.
    c.graph.rtk_gate = false;
    QCOMPARE(graph::proposalPairs(s.set, aliased, s.prior, c).size(), size_t(0));
  }

  // random-2026-23: strips 44 m apart at 81 m height share much of their footprints, but no
  // keyframes come within the 12 m radius.
  void stripsFarApartGetProposalsFromTheWideRadius() {
    auto s = strips({0.0, 44.0, 500.0});
    graph::SceneGraphConfig c;
    auto pairs = graph::proposalPairs(s.set, {}, s.prior, c);
    QVERIFY(proposedBetween(pairs, s.set, 0, 1) > 0);
    QCOMPARE(proposedBetween(pairs, s.set, 0, 2), size_t(0));  // 500 m: no footprint shared
    QCOMPARE(proposedBetween(pairs, s.set, 1, 2), size_t(0));
    for (const auto& [a, b] : pairs) QCOMPARE(b, a + kLine);
    c.proposals.wide_radius_m = c.proposals.radius_m;  // off
    QCOMPARE(graph::proposalPairs(s.set, {}, s.prior, c).size(), size_t(0));
    // Within the radius, the wide one is not used: the nearest pairs are the same.
    auto near = strips({0.0, 8.0});
    pairs = graph::proposalPairs(near.set, {}, near.prior, graph::SceneGraphConfig{});
    for (const auto& [a, b] : pairs) QCOMPARE(b, a + kLine);
  }

  // Two submaps sharing 17 m of their 100 m: a fitness of about 0.2, below what a descriptor
  // loop needs; proposed by RTK (and then gated by it), the loop is verified.
  void aProposalSharingPartOfItsFootprintIsVerified() {
    graph::KeyframeSet set;
    set.by_session.resize(2);
    for (int s = 0; s < 2; ++s) {
      graph::Keyframe kf;
      kf.session = s;
      kf.cloud = groundAndWalls(s == 0 ? 0.0f : 83.0f);
      set.by_session[size_t(s)].push_back(set.keyframes.size());
      set.keyframes.push_back(std::move(kf));
    }
    Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
    guess.translation() = Eigen::Vector3d(0.3, -0.2, 0.0);  // RTK's placement error
    const graph::LoopConfig c;
    const Loop descriptor = graph::verifyLoop(set, 0, 1, guess, c);
    QVERIFY2(!descriptor.verified, descriptor.verification_reason.c_str());
    QVERIFY2(descriptor.icp_fitness > c.proposal_min_fitness &&
                 descriptor.icp_fitness < c.icp.min_fitness,
             qPrintable(QString::number(descriptor.icp_fitness)));
    const Loop proposed = graph::verifyLoop(set, 0, 1, guess, c, /*rtk_proposed=*/true);
    QVERIFY2(proposed.verified, proposed.verification_reason.c_str());
    QVERIFY(proposed.rtk_proposed);
    QVERIFY2(proposed.T_a_b.translation().norm() < 0.05,
             qPrintable(QString::number(proposed.T_a_b.translation().norm())));
    // Too little shared (5 m of 100): not even a proposal is verified.
    set.keyframes[1].cloud = groundAndWalls(95.0f);
    const Loop sliver = graph::verifyLoop(set, 0, 1, guess, c, true);
    QVERIFY2(!sliver.verified, qPrintable(QString::number(sliver.icp_fitness)));
  }
};

QTEST_APPLESS_MAIN(TestRtkProposals)
#include "test_rtk_proposals.moc"
