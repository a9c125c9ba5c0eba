// Unheld spans on synthetic flights whose odometry drifts in a known way: the predicted error
// of a stretch held by nothing is compared with the error the odometry really makes there.
#include <QtTest>
#include <cmath>

#include "eval/held_spans.h"

using namespace umf;

namespace {

constexpr double kDt = 0.2, kSpeed = 10.0;

// A straight flight along x at constant speed, n scans.
Trajectory straightTruth(size_t n) {
  Trajectory truth;
  for (size_t i = 0; i < n; ++i) {
    StampedPose p;
    p.t_s = 100.0 + kDt * double(i);
    p.T_world_body.translation() = Eigen::Vector3d(kSpeed * kDt * double(i), 0.0, 0.0);
    truth.push_back(p);
  }
  return truth;
}

// The truth integrated with a heading that drifts by `yaw_rate` (rad/s): an error growing with
// the square of the distance, as a gyro bias makes it.
Trajectory drifting(const Trajectory& truth, double yaw_rate) {
  Trajectory odometry = truth;
  for (size_t i = 1; i < truth.size(); ++i) {
    const Eigen::Isometry3d step = truth[i - 1].T_world_body.inverse() * truth[i].T_world_body;
    const Eigen::Isometry3d bias(Eigen::AngleAxisd(yaw_rate * kDt, Eigen::Vector3d::UnitZ()));
    odometry[i].T_world_body = odometry[i - 1].T_world_body * bias * step;
  }
  return odometry;
}

// What a solver does where nothing holds the track: the odometry anchored at scan `anchor`.
void followOdometryFrom(size_t anchor, size_t from, size_t to, const Trajectory& odometry,
                        Trajectory& solved) {
  const Eigen::Isometry3d T = solved[anchor].T_world_body * odometry[anchor].T_world_body.inverse();
  for (size_t k = from; k <= to; ++k) solved[k].T_world_body = T * odometry[k].T_world_body;
}

double errorAt(const Trajectory& a, const Trajectory& b, size_t k) {
  return (a[k].T_world_body.translation() - b[k].T_world_body.translation()).norm();
}

}  // namespace

class TestHeldSpans : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  // The last 30 % held by nothing: measured on held stretches of the same length.
  void aTailIsPredictedFromStretchesOfItsLength() {
    const auto truth = straightTruth(500);
    const auto odometry = drifting(truth, 1e-3);
    std::vector<bool> held(500, true);
    for (size_t i = 350; i < 500; ++i) held[i] = false;
    Trajectory solved = truth;
    followOdometryFrom(349, 350, 499, odometry, solved);
    const auto spans = eval::unheldSpans(odometry, solved, held);
    QCOMPARE(spans.size(), size_t(1));
    const auto& span = spans.front();
    QCOMPARE(span.first, size_t(350));
    QCOMPARE(span.last, size_t(499));
    QVERIFY(!span.bridged && !span.extrapolated);
    QVERIFY(span.windows >= 5);
    QVERIFY(std::abs(span.length_m - 300.0) < 1.0);
    const double actual = errorAt(solved, truth, 499);
    qInfo("tail: predicted %.3f m, actual %.3f m", span.predicted_error_m, actual);
    QVERIFY(actual > 0.5);  // the drift is real
    QVERIFY(std::abs(span.predicted_error_m - actual) < 0.1 * actual);
  }

  // The last 70 % held by nothing: no held stretch is that long, so the error is measured on
  // shorter ones and scaled up by the growth they show (quadratic for a heading bias).
  void aLongTailIsExtrapolatedWithTheMeasuredGrowth() {
    const auto truth = straightTruth(500);
    const auto odometry = drifting(truth, 1e-3);
    std::vector<bool> held(500, true);
    for (size_t i = 150; i < 500; ++i) held[i] = false;
    Trajectory solved = truth;
    followOdometryFrom(149, 150, 499, odometry, solved);
    const auto spans = eval::unheldSpans(odometry, solved, held);
    QCOMPARE(spans.size(), size_t(1));
    QVERIFY(spans.front().extrapolated);
    QVERIFY(spans.front().measured_length_m < spans.front().length_m);
    const double actual = errorAt(solved, truth, 499);
    qInfo("long tail: predicted %.3f m (measured at %.0f m), actual %.3f m",
          spans.front().predicted_error_m, spans.front().measured_length_m, actual);
    QVERIFY(std::abs(spans.front().predicted_error_m - actual) < 0.25 * actual);
  }

  // A gap held on both sides: its error is what is left after the mismatch at its far end is
  // spread over it, far less than a one-sided tail of the same length.
  void aBridgedGapIsPredictedAfterTheEndsAreMatched() {
    const auto truth = straightTruth(600);
    const auto odometry = drifting(truth, 1e-3);
    std::vector<bool> held(600, true);
    for (size_t i = 250; i < 350; ++i) held[i] = false;
    Trajectory solved = truth;  // a gap bridged: odometry bent linearly onto both ends
    followOdometryFrom(249, 250, 350, odometry, solved);
    const Eigen::Vector3d mismatch =
        solved[350].T_world_body.translation() - truth[350].T_world_body.translation();
    double actual = 0.0;
    for (size_t k = 250; k <= 350; ++k) {
      solved[k].T_world_body.translation() -= double(k - 249) / 101.0 * mismatch;
      actual = std::max(actual, errorAt(solved, truth, k));
    }
    solved[350] = truth[350];
    const auto spans = eval::unheldSpans(odometry, solved, held);
    QCOMPARE(spans.size(), size_t(1));
    QVERIFY(spans.front().bridged);
    qInfo("gap: predicted %.3f m, actual %.3f m, one-sided %.3f m", spans.front().predicted_error_m,
          actual, mismatch.norm());
    QVERIFY(std::abs(spans.front().predicted_error_m - actual) < 0.15 * actual);
    QVERIFY(spans.front().predicted_error_m < 0.5 * mismatch.norm());
  }

  // A hover is held by nothing for seconds but flies no distance: nothing to drift over.
  void aHoverDriftsNothing() {
    auto truth = straightTruth(300);
    for (size_t i = 0; i < 60; ++i) truth[i].T_world_body.translation() = Eigen::Vector3d::Zero();
    for (size_t i = 60; i < 300; ++i)
      truth[i].T_world_body.translation().x() = kSpeed * kDt * double(i - 60);
    const auto odometry = drifting(truth, 1e-3);
    std::vector<bool> held(300, true);
    for (size_t i = 0; i < 58; ++i) held[i] = false;
    Trajectory solved = truth;
    followOdometryFrom(58, 0, 57, odometry, solved);
    const auto spans = eval::unheldSpans(odometry, solved, held);
    QVERIFY(spans.empty() || spans.front().predicted_error_m < 0.01);
  }

  void nothingHeldOrNothingMissingOrMismatchedInput() {
    const auto truth = straightTruth(100);
    QVERIFY(eval::unheldSpans(truth, truth, std::vector<bool>(100, true)).empty());
    const auto none = eval::unheldSpans(truth, truth, std::vector<bool>(100, false));
    QCOMPARE(none.size(), size_t(1));
    QCOMPARE(none.front().predicted_error_m, -1.0);  // nothing to measure the drift on
    QVERIFY(eval::unheldSpans(truth, truth, std::vector<bool>(99, false)).empty());
    Trajectory shorter(truth.begin(), truth.end() - 1);
    QVERIFY(eval::unheldSpans(truth, shorter, std::vector<bool>(100, false)).empty());
  }
};

QTEST_APPLESS_MAIN(TestHeldSpans)
#include "test_held_spans.moc"
