#include <QtTest>
#include <random>

#include "eval/overlap_qa.h"

using namespace umf;

namespace {
// Ground at height z over [x0, x1) × [0, 30), 0.2 m grid with 1 cm noise; `bump` raises a
// 5 m × 5 m patch at x 25..30, y 10..15 by 0.5 m.
PointCloud ground(float x0, float x1, float z, bool bump, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, 0.01f);
  PointCloud cloud;
  for (float x = x0 + 0.1f; x < x1; x += 0.2f)
    for (float y = 0.1f; y < 30.f; y += 0.2f) {
      const bool raised = bump && x >= 25.f && x < 30.f && y >= 10.f && y < 15.f;
      cloud.points.emplace_back(x, y, z + (raised ? 0.5f : 0.f) + noise(rng));
    }
  return cloud;
}
}  // namespace

class TestOverlapQa : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void shiftedSessionsShowTheirSeparationAndTheBumpIsFlagged() {
    const std::vector<PointCloud> sessions = {ground(0, 40, 0.f, true, 1),
                                              ground(20, 60, 0.1f, false, 2),
                                              ground(100, 120, 0.f, false, 3)};
    eval::OverlapConfig config;
    config.tolerance_m = 0.15;
    const auto pairs = eval::overlapQa(sessions, config);
    QCOMPARE(pairs.size(), size_t(1));  // the third session overlaps nothing
    const auto& p = pairs[0];
    QCOMPARE(p.session_a, 0);
    QCOMPARE(p.session_b, 1);
    QVERIFY2(std::abs(p.overlap_area_m2 - 600.0) < 40.0,
             qPrintable(QString::number(p.overlap_area_m2)));
    QVERIFY(p.plane_pairs > 100);
    // Mostly 0.1 m apart, 0.4 m over the bump (4 of ~145 planar voxels).
    QVERIFY2(std::abs(p.separation_mean_m - 0.108) < 0.02,
             qPrintable(QString::number(p.separation_mean_m)));
    QVERIFY2(p.separation_p95_m >= 0.09, qPrintable(QString::number(p.separation_p95_m)));
    QVERIFY2(std::abs(p.dz_mean_m - (-0.1 + 0.5 * 25.0 / 600.0)) < 0.02,
             qPrintable(QString::number(p.dz_mean_m)));
    QCOMPARE(p.flagged.size(), size_t(1));
    QVERIFY2(std::abs(p.flagged[0].area_m2 - 25.0) <= 6.0,
             qPrintable(QString::number(p.flagged[0].area_m2)));
    QVERIFY(std::abs(p.flagged[0].mean_dz_m - 0.4) < 0.03);
    QVERIFY((p.flagged[0].centre - Eigen::Vector2d(27.5, 12.5)).norm() < 0.8);
    QVERIFY(std::abs(p.raster.sample(27.5, 12.5) - 0.4f) < 0.03f);
    QVERIFY(std::abs(p.raster.sample(35.0, 25.0) + 0.1f) < 0.03f);
    QVERIFY(std::isnan(p.raster.sample(10.0, 10.0)));  // only session A there

    // Colours: red over the bump (A above B), bluish elsewhere.
    const auto rgb = eval::colourizeDifference(p.raster, 0.5);
    QCOMPARE(rgb.size(), size_t(p.raster.width * p.raster.height * 3));
    auto pixel = [&](double x, double y) {
      const int col = int((x - p.raster.x0) / p.raster.cell_m);
      const int row = p.raster.height - 1 - int((y - p.raster.y0) / p.raster.cell_m);
      const uint8_t* px = &rgb[(size_t(row) * size_t(p.raster.width) + size_t(col)) * 3];
      return std::array<int, 3>{px[0], px[1], px[2]};
    };
    const auto bump = pixel(27.5, 12.5), flat = pixel(35.0, 25.0);
    QVERIFY(bump[0] > 200 && bump[2] < 60);
    QVERIFY(flat[2] > flat[0] + 30);

    const std::string csv = eval::overlapCsv(pairs, {"north", "south", "far"});
    QVERIFY(csv.rfind("session_a,session_b,overlap_area_m2", 0) == 0);
    QVERIFY(csv.find("\nnorth,south,") != std::string::npos);
  }

  void identicalSessionsAreNotFlagged() {
    const std::vector<PointCloud> sessions = {ground(0, 30, 0.f, false, 4),
                                              ground(0, 30, 0.f, false, 5)};
    const auto pairs = eval::overlapQa(sessions);
    QCOMPARE(pairs.size(), size_t(1));
    QVERIFY(pairs[0].separation_mean_m < 0.01);
    QVERIFY(pairs[0].dz_abs_p95_m < 0.03);
    QVERIFY(pairs[0].flagged.empty());
  }
};

QTEST_APPLESS_MAIN(TestOverlapQa)
#include "test_overlap_qa.moc"
