#include <Eigen/Eigenvalues>
#include <QtTest>
#include <map>
#include <random>

#include "place/btc.h"
#include "place/icp.h"
#include "place/point_tree.h"
#include "place/side_tree.h"
#include "place/voxel_grid.h"
#include "sim/scene_sampler.h"

using namespace umf;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Points of the demo scene within `radius` of `centre` (horizontally), expressed in a frame
// whose pose in the scene is T_scene_frame.
std::vector<Eigen::Vector3f> submap(const PointCloud& scene, const Eigen::Vector2f& centre,
                                    float radius, const Eigen::Isometry3f& T_scene_frame) {
  std::vector<Eigen::Vector3f> out;
  const Eigen::Isometry3f T_frame_scene = T_scene_frame.inverse();
  for (const auto& p : scene.points)
    if ((p.head<2>() - centre).norm() < radius) out.push_back(T_frame_scene * p);
  return place::voxelDownsample(out, 0.25f);
}

Eigen::Isometry3f pose(float yaw_deg, const Eigen::Vector3f& t) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() =
      Eigen::AngleAxisf(float(yaw_deg * kPi / 180.0), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}

double rotationDeg(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle() * 180.0 / kPi;
}

}  // namespace

class TestPlace : public QObject {
  Q_OBJECT
  PointCloud scene_;
  std::vector<Eigen::Vector3f> a_, b_;
  Eigen::Isometry3d T_a_b_true_;

 private Q_SLOTS:
  void initTestCase() {
    scene_ = sim::demoCloud(3'000'000);
    QVERIFY(scene_.size() > 1'000'000);
    // Two overlapping submaps, the second 15 m away and turned by 40° (gravity-aligned both).
    const Eigen::Isometry3f T_scene_a = pose(0.0f, {0, 0, 0});
    const Eigen::Isometry3f T_scene_b = pose(40.0f, {15, 8, 0.5f});
    a_ = submap(scene_, {0, 0}, 70.0f, T_scene_a);
    b_ = submap(scene_, {15, 8}, 70.0f, T_scene_b);
    T_a_b_true_ = (T_scene_a.inverse() * T_scene_b).cast<double>();
  }

  void descriptorHasKeypointsAndTriangles() {
    const auto d = place::extractBtc(a_, {});
    QVERIFY2(d.keypoints.size() >= 30, qPrintable(QString::number(d.keypoints.size())));
    QVERIFY(d.triangles.size() >= 100);
    for (const auto& t : d.triangles) {
      QVERIFY(t.sides[0] <= t.sides[1] && t.sides[1] <= t.sides[2]);
      QVERIFY(t.sides[0] >= 3.0f && t.sides[2] <= 50.0f);
    }
    QVERIFY(!d.planes.empty());
  }

  void retrievalAndVerificationRecoverATurnedSubmap() {
    place::BtcDatabase db;
    db.add(place::extractBtc(a_, {}));
    const auto query = place::extractBtc(b_, {});
    const auto candidates = db.query(query, [](size_t) { return true; });
    QVERIFY(!candidates.empty());
    const auto match = db.verify(query, candidates.front());
    QVERIFY2(
        match.ok,
        qPrintable(
            QString("overlap %1, pairs %2").arg(match.plane_overlap).arg(match.consistent_pairs)));
    const Eigen::Isometry3d E = T_a_b_true_.inverse() * match.T_db_query;
    QVERIFY2(E.translation().norm() < 1.0, qPrintable(QString::number(E.translation().norm())));
    QVERIFY(rotationDeg(E.linear()) < 2.0);
  }

  void databaseRejectsFilteredFramesAndHasNoFrameLimit() {
    place::BtcDatabase db;
    const auto d = place::extractBtc(a_, {});
    for (int i = 0; i < 70'000; ++i) db.add(place::BtcDescriptor{});  // > 16-bit ids
    const size_t id = db.add(d);
    QCOMPARE(id, size_t(70'000));
    const auto all = db.query(d, [](size_t) { return true; });
    QVERIFY(!all.empty() && all.front().frame == id);
    QVERIFY(db.query(d, [&](size_t f) { return f != id; }).empty());
  }

  // A batch's searches run together in index order; each query must still get exactly what
  // it gets alone: the same frames, votes and triangle pairs in the same order.
  void batchQueriesGiveWhatSingleQueriesGive() {
    place::BtcDatabase db;
    std::vector<place::BtcDescriptor> queries;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector2f centre(-30.0f + 12.0f * float(i), 5.0f * float(i % 2));
      const auto T = pose(25.0f * float(i), {centre.x(), centre.y(), 0.0f});
      db.add(place::extractBtc(submap(scene_, centre, 40.0f, T), {}));
      const auto U = pose(-15.0f * float(i), {centre.x() + 6.0f, centre.y() - 4.0f, 0.0f});
      queries.push_back(place::extractBtc(submap(scene_, centre, 40.0f, U), {}));
    }
    std::vector<const place::BtcDescriptor*> batch;
    std::vector<std::vector<uint8_t>> accepted;
    for (size_t q = 0; q < queries.size(); ++q) {
      batch.push_back(&queries[q]);
      accepted.emplace_back(db.size(), 1);
      accepted.back()[q] = 0;  // each query blind to a different frame
    }
    double search_s = -1.0;
    const auto together = db.queryBatch(batch, accepted, &search_s);
    QCOMPARE(together.size(), queries.size());
    QVERIFY(search_s >= 0.0);
    size_t pairs = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
      const auto alone = db.query(queries[q], [&](size_t f) { return f != q; });
      QCOMPARE(together[q].size(), alone.size());
      for (size_t c = 0; c < alone.size(); ++c) {
        QCOMPARE(together[q][c].frame, alone[c].frame);
        QVERIFY(together[q][c].frame != q);
        QCOMPARE(together[q][c].votes, alone[c].votes);
        QCOMPARE(together[q][c].pairs.size(), alone[c].pairs.size());
        for (size_t p = 0; p < alone[c].pairs.size(); ++p) {
          QCOMPARE(together[q][c].pairs[p].query_triangle, alone[c].pairs[p].query_triangle);
          QCOMPARE(together[q][c].pairs[p].db_triangle, alone[c].pairs[p].db_triangle);
        }
        pairs += alone[c].pairs.size();
      }
    }
    QVERIFY2(pairs > 100, qPrintable(QString::number(pairs)));  // the queries found something
  }

  // The tree owns its entries; one rebuilt after more adds (its entries put back in frame
  // order) answers exactly as one built from all the frames at once.
  void databaseGrownAfterAQueryAnswersAsOneBuiltAtOnce() {
    std::vector<place::BtcDescriptor> frames;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector2f centre(-30.0f + 12.0f * float(i), 5.0f * float(i % 2));
      frames.push_back(place::extractBtc(
          submap(scene_, centre, 40.0f, pose(25.0f * float(i), {centre.x(), centre.y(), 0.0f})),
          {}));
    }
    const auto query = place::extractBtc(
        submap(scene_, {0.0f, 3.0f}, 40.0f, pose(-15.0f, {6.0f, -1.0f, 0.0f})), {});
    place::BtcDatabase at_once, grown;
    for (const auto& f : frames) at_once.add(f);
    for (size_t i = 0; i < 3; ++i) grown.add(frames[i]);
    const auto early = grown.query(query, [](size_t) { return true; });
    for (size_t i = 3; i < frames.size(); ++i) grown.add(frames[i]);
    const auto a = at_once.query(query, [](size_t) { return true; });
    const auto b = grown.query(query, [](size_t) { return true; });
    QVERIFY(!a.empty());
    for (const auto& c : early) QVERIFY(c.frame < 3);
    QCOMPARE(b.size(), a.size());
    for (size_t c = 0; c < a.size(); ++c) {
      QCOMPARE(b[c].frame, a[c].frame);
      QCOMPARE(b[c].votes, a[c].votes);
      QCOMPARE(b[c].pairs.size(), a[c].pairs.size());
      for (size_t p = 0; p < a[c].pairs.size(); ++p)
        QCOMPARE(b[c].pairs[p].db_triangle, a[c].pairs[p].db_triangle);
    }
  }

  // Grids merged (the keyframe pass's segments into submaps) hold what one grid of all the
  // points holds: the same voxels in the same order, the same centroids to rounding.
  void mergedVoxelGridsEqualOneGridOfAllPoints() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-20.0f, 20.0f);
    place::VoxelAccumulator whole(0.5f);
    place::VoxelAccumulator segment(0.5f);  // cleared and refilled, as the keyframe pass does
    std::vector<place::SortedVoxels> sorted;
    for (int part = 0; part < 3; ++part) {
      for (int i = 0; i < 4000; ++i) {
        const Eigen::Vector3f p(u(rng), u(rng), 0.1f * u(rng));
        whole.add(p), segment.add(p);
      }
      sorted.push_back(segment.sorted());
      QVERIFY(segment.voxels() > 1000);
      segment.clear();
      QCOMPARE(segment.voxels(), size_t(0));
    }
    std::vector<const place::SortedVoxels*> parts;
    for (const auto& part : sorted) parts.push_back(&part);
    const Eigen::Vector3d origin(3.0, -2.0, 1.0);
    const auto expected = whole.centroids(origin), got = place::mergedCentroids(parts, origin);
    QCOMPARE(got.size(), expected.size());
    QVERIFY(got.size() > 1000 && got.size() < 12000);  // voxels hold several points
    for (size_t i = 0; i < got.size(); ++i) QVERIFY((got[i] - expected[i]).norm() < 1e-5f);
    const auto at_zero = whole.centroids();
    QVERIFY((at_zero[0] - (expected[0] + origin.cast<float>())).norm() < 1e-5f);
  }

  // A scan added at once (runs of points in one voxel, voxels fetched ahead) gives the sums
  // that adding its points one by one gives, to the bit, and the same voxel order.
  void pointsAddedAtOnceGiveTheSumsOfOneByOne() {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-30.0f, 30.0f);
    std::bernoulli_distribution repeat(0.4);
    place::VoxelAccumulator one_by_one(0.25f), at_once(0.25f);
    for (int scan = 0; scan < 5; ++scan) {
      std::vector<Eigen::Vector3f> points;
      for (int i = 0; i < 20000; ++i) {
        // Scans run along their lines: consecutive points often share a voxel.
        if (!points.empty() && repeat(rng))
          points.push_back(points.back() + Eigen::Vector3f(0.01f, 0.0f, 0.0f));
        else
          points.emplace_back(u(rng), u(rng), 0.1f * u(rng));
      }
      for (const auto& p : points) one_by_one.add(p);
      at_once.add(points);
    }
    at_once.add(std::vector<Eigen::Vector3f>{});  // nothing to add is no change
    const auto expected = one_by_one.centroids(), got = at_once.centroids();
    QCOMPARE(got.size(), expected.size());
    QVERIFY(got.size() > 50000);
    for (size_t i = 0; i < got.size(); ++i) QVERIFY(got[i] == expected[i]);
  }

  // What merging grids into one in turn gives, written plainly: each voxel's sums added part
  // after part, the voxels in the order the merged grid first met them (the first part that
  // holds one, then its place in that part's own insertion order).
  static std::vector<Eigen::Vector3f> foldedCentroids(const std::vector<place::SortedVoxels>& parts,
                                                      const Eigen::Vector3d& origin) {
    struct Voxel {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      uint64_t count = 0;
      std::pair<size_t, uint32_t> first_seen;
    };
    std::map<place::VoxelKey, Voxel> voxels;
    for (size_t p = 0; p < parts.size(); ++p)
      for (size_t i = 0; i < parts[p].size(); ++i) {
        const place::SortedVoxels::Voxel& voxel = parts[p].voxels[i];
        auto [it, inserted] = voxels.try_emplace(voxel.key);
        if (inserted) it->second.first_seen = {p, voxel.order};
        it->second.sum += voxel.sum;
        it->second.count += voxel.count;
      }
    std::vector<const Voxel*> in_order;
    for (const auto& [key, voxel] : voxels) in_order.push_back(&voxel);
    std::sort(in_order.begin(), in_order.end(),
              [](const Voxel* a, const Voxel* b) { return a->first_seen < b->first_seen; });
    std::vector<Eigen::Vector3f> out;
    for (const Voxel* v : in_order)
      out.push_back((v->sum / double(v->count) - origin).cast<float>());
    return out;
  }

  // The keyframe pass builds a submap from its segments' sorted voxels: the same centroids,
  // to the bit and in the same order, as merging the segments' grids into one in turn.
  void sortedSegmentsMergeAsGridsMerge() {
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> u(-15.0f, 15.0f);
    std::vector<place::VoxelAccumulator> segments;
    for (int part = 0; part < 7; ++part) {
      place::VoxelAccumulator segment(0.25f);
      // Overlapping windows, one of them empty, one small: parts hold some voxels in common.
      const int points = part == 3 ? 0 : (part == 5 ? 30 : 6000);
      std::vector<Eigen::Vector3f> scan;
      for (int i = 0; i < points; ++i)
        scan.emplace_back(u(rng) + float(part), u(rng) - 2.0f * float(part), 0.1f * u(rng));
      segment.add(scan);
      segments.push_back(std::move(segment));
    }
    const Eigen::Vector3d origin(1.5, -0.5, 0.25);
    std::vector<place::SortedVoxels> sorted;
    for (const auto& segment : segments) sorted.push_back(segment.sorted());
    std::vector<const place::SortedVoxels*> parts;
    for (const auto& part : sorted) parts.push_back(&part);
    for (const auto& part : sorted)
      for (size_t i = 1; i < part.size(); ++i) QVERIFY(part.voxels[i - 1].key < part.voxels[i].key);
    const auto expected = foldedCentroids(sorted, origin);
    const auto got = place::mergedCentroids(parts, origin);
    QCOMPARE(got.size(), expected.size());
    QVERIFY(got.size() > 10000);
    for (size_t i = 0; i < got.size(); ++i) QVERIFY(got[i] == expected[i]);
    QVERIFY(place::mergedCentroids({}, origin).empty());
  }

  void radixOrderSortsStably() {
    std::mt19937_64 rng(17);
    std::vector<uint64_t> keys(5000);
    for (auto& k : keys) k = rng() % 3 == 0 ? 42 : (rng() >> 1) % 100000;  // many ties
    keys[7] = ~uint64_t(0) >> 1;                                           // the top digit too
    const auto order = place::sortedOrder(keys);
    std::vector<uint32_t> expected(keys.size());
    for (uint32_t i = 0; i < expected.size(); ++i) expected[i] = i;
    std::stable_sort(expected.begin(), expected.end(),
                     [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
    QVERIFY(order == expected);
    QVERIFY(place::sortedOrder({}).empty());
  }

  void sideTreeFindsTheBruteForceNearestAndSkipsRejectedFrames() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 20.0f);
    std::vector<place::SideEntry> entries(5000);
    for (uint32_t i = 0; i < entries.size(); ++i) {
      for (int k = 0; k < 6; ++k) entries[i].key[k] = u(rng);
      entries[i].frame = i % 50;
    }
    const place::SideTree tree(entries);
    const auto accept = [](uint32_t frame) { return frame % 3 != 0; };
    std::vector<uint8_t> table(50);
    for (uint32_t f = 0; f < table.size(); ++f) table[f] = accept(f);
    std::vector<place::SideNeighbour> found, by_table;
    for (int q = 0; q < 20; ++q) {
      place::TriangleKey key;
      for (int k = 0; k < 6; ++k) key[k] = u(rng);
      const float radius = 6.0f;
      const float side_radius = q % 2 ? 4.0f : 100.0f;  // half the queries gated on the sides
      tree.nearest(key, radius, side_radius, 16, accept, found);
      tree.nearest(key, radius, side_radius, 16, table, by_table);  // the filter as a table
      QCOMPARE(by_table.size(), found.size());
      for (size_t k = 0; k < found.size(); ++k) QCOMPARE(by_table[k].entry, found[k].entry);
      std::vector<float> brute;  // squared distances of every accepted entry in the ball
      for (const auto& e : entries)
        if (accept(e.frame) && (e.key - key).squaredNorm() <= radius * radius &&
            (e.key.head<3>() - key.head<3>()).squaredNorm() <= side_radius * side_radius)
          brute.push_back((e.key - key).squaredNorm());
      std::sort(brute.begin(), brute.end());
      QCOMPARE(found.size(), std::min<size_t>(16, brute.size()));
      for (size_t k = 0; k < found.size(); ++k) {
        QCOMPARE(found[k].distance2, brute[k]);  // nearest first, the same distances
        QVERIFY(accept(tree.entries()[found[k].entry].frame));
      }
    }
  }

  void pointTreeFindsTheBruteForceNearestWithinTheGate() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-30.0f, 30.0f);
    std::vector<Eigen::Vector3f> points(20000);
    for (auto& p : points) p = {u(rng), u(rng), 0.1f * u(rng)};
    points.push_back(points[17]);  // a duplicate: either copy is right
    const place::PointTree tree(points);
    QCOMPARE(tree.size(), points.size());
    for (int q = 0; q < 500; ++q) {
      const Eigen::Vector3f p(u(rng), u(rng), u(rng));
      const float gate2 = q % 2 ? 1.0f : 9.0f;
      float best2 = INFINITY;
      for (const auto& x : points) best2 = std::min(best2, (x - p).squaredNorm());
      float d2 = -1.0f;
      const int found = tree.nearest(p, gate2, d2);
      if (best2 > gate2) {
        QCOMPARE(found, -1);
        continue;
      }
      QVERIFY(found >= 0);
      QCOMPARE(d2, best2);
      QCOMPARE((points[size_t(found)] - p).squaredNorm(), best2);
    }
    float unused = 0.0f;
    QCOMPARE(place::PointTree().nearest({0, 0, 0}, 1e9f, unused), -1);
  }

  void icpConvergesFromAPerturbedGuessWithInformation() {
    const place::IcpTarget target(a_);
    Eigen::Isometry3d guess = T_a_b_true_;
    guess.translation() += Eigen::Vector3d(1.0, -0.8, 0.3);
    guess.linear() =
        guess.linear() *
        Eigen::AngleAxisd(3.0 * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto r = place::icpPointToPlane(b_, target, guess);
    QVERIFY2(r.accepted, qPrintable(QString("fitness %1 rmse %2").arg(r.fitness).arg(r.rmse_m)));
    const Eigen::Isometry3d E = T_a_b_true_.inverse() * r.T_target_source;
    QVERIFY2(E.translation().norm() < 0.15, qPrintable(QString::number(E.translation().norm())));
    QVERIFY(rotationDeg(E.linear()) < 0.3);
    const Eigen::SelfAdjointEigenSolver<place::Matrix6d> eig(r.information);
    QVERIFY(eig.eigenvalues().minCoeff() > 0.0);
  }

  void adjointMovesATwistAcrossAPose() {
    // exp(ξ) T = T exp(Ad(T⁻¹) ξ) to first order.
    const Eigen::Isometry3d T = pose(30.0f, {3, -2, 1}).cast<double>();
    Eigen::Matrix<double, 6, 1> xi;
    xi << 1e-4, -2e-4, 3e-4, 2e-4, 1e-4, -1e-4;
    auto exp = [](const Eigen::Matrix<double, 6, 1>& x) {
      Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
      E.linear() =
          Eigen::AngleAxisd(x.tail<3>().norm(), x.tail<3>().normalized()).toRotationMatrix();
      E.translation() = x.head<3>();
      return E;
    };
    const Eigen::Isometry3d left = exp(xi) * T;
    const Eigen::Isometry3d right = T * exp(place::adjoint(T.inverse()) * xi);
    QVERIFY((left.matrix() - right.matrix()).norm() < 1e-6);
  }
};

QTEST_APPLESS_MAIN(TestPlace)
#include "test_place.moc"
