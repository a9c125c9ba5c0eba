#include <QtTest>
#include <random>

#include "eval/map_eval.h"
#include "eval/trajectory_eval.h"

using namespace umf;

namespace {
// A 30 m × 30 m plane at z = 0 with Gaussian thickness `sigma`, 0.1 m grid.
std::vector<Eigen::Vector3f> plane(float sigma, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 300; ++i)
    for (int j = 0; j < 300; ++j)
      pts.emplace_back(i * 0.1f + 0.05f, j * 0.1f + 0.05f, 1.5f + sigma * noise(rng));
  return pts;
}
}  // namespace

class TestMapEval : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void identicalMapsHaveZeroAwd() {
    const auto map = plane(0.02f, 1);
    const auto r = eval::evaluateMap(map, map);
    QVERIFY(r.voxels_compared >= 100);
    QVERIFY(r.awd_m < 1e-6);
  }

  void shiftedMapHasAwdOfTheShift() {
    const auto ref = plane(0.02f, 1);
    auto est = ref;
    for (auto& p : est) p.z() += 0.1f;  // inside the same 3 m voxels (z from 1.5 m)
    const auto r = eval::evaluateMap(est, ref);
    QVERIFY2(std::abs(r.awd_m - 0.1) < 0.005, qPrintable(QString::number(r.awd_m)));
  }

  void thickenedPlaneIsFartherThanASharpOne() {
    const auto ref = plane(0.0f, 1);
    const auto sharp = eval::evaluateMap(plane(0.01f, 2), ref);
    const auto thick = eval::evaluateMap(plane(0.08f, 3), ref);
    QVERIFY2(thick.awd_m > sharp.awd_m + 0.04,
             qPrintable(QString("%1 vs %2").arg(thick.awd_m).arg(sharp.awd_m)));
  }

  void wassersteinMatchesTheClosedFormForCommutingCovariances() {
    // Diagonal covariances commute: W2² = |Δμ|² + Σ (σ1ᵢ − σ2ᵢ)².
    const Eigen::Vector3d mu1(0, 0, 0), mu2(0.3, -0.1, 0.2);
    const Eigen::Vector3d s1(0.5, 0.2, 0.05), s2(0.1, 0.4, 0.05);
    const double expected = std::sqrt((mu1 - mu2).squaredNorm() + (s1 - s2).squaredNorm());
    const double w = eval::wasserstein2(mu1, s1.cwiseAbs2().asDiagonal().toDenseMatrix(), mu2,
                                        s2.cwiseAbs2().asDiagonal().toDenseMatrix());
    QVERIFY(std::abs(w - expected) < 1e-9);
  }

  void ateOfAShiftedTrajectory() {
    Trajectory truth, est;
    for (int i = 0; i < 200; ++i) {
      StampedPose p;
      p.t_s = i * 0.1;
      p.T_world_body.translation() = Eigen::Vector3d(i * 1.0, 5.0 * std::sin(i * 0.05), 0.0);
      truth.push_back(p);
      p.T_world_body.translation() += Eigen::Vector3d(0.3, 0.4, 0.0);
      est.push_back(p);
    }
    const auto e = eval::trajectoryError({est}, {truth});
    QVERIFY(std::abs(e.ate_m - 0.5) < 1e-9);
    QVERIFY(e.ate_aligned_m < 1e-6);
    QVERIFY(e.rpe_percent < 1e-6);
  }
};

QTEST_APPLESS_MAIN(TestMapEval)
#include "test_map_eval.moc"
