#include <QtTest>
#include <cmath>

#include "rtk/dtw.h"
#include "rtk/motion_window.h"

using namespace umf::rtk;

class TestDtw : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void identicalSequencesGiveTheDiagonal() {
    std::vector<double> a;
    for (int i = 0; i < 50; ++i) a.push_back(i * i * 0.01);
    const auto r = dtw(a, a);
    QCOMPARE(r.total_cost, 0.0);
    QCOMPARE(r.path.size(), a.size());
    for (size_t k = 0; k < r.path.size(); ++k) QCOMPARE(r.path[k], std::make_pair(int(k), int(k)));
  }

  void pathIsMonotoneContinuousAndSpansBothCorners() {
    std::vector<double> a, b;
    for (int i = 0; i < 300; ++i) a.push_back(std::sin(i * 0.05) + i * 0.02);
    for (int j = 0; j < 140; ++j) b.push_back(std::sin(j * 0.107) + j * 0.043);
    const auto r = dtw(a, b);
    QCOMPARE(r.path.front(), std::make_pair(0, 0));
    QCOMPARE(r.path.back(), std::make_pair(299, 139));
    for (size_t k = 1; k < r.path.size(); ++k) {
      const int di = r.path[k].first - r.path[k - 1].first,
                dj = r.path[k].second - r.path[k - 1].second;
      QVERIFY(di >= 0 && dj >= 0 && di <= 1 && dj <= 1 && di + dj >= 1);
    }
    QVERIFY(r.display_cost.rows() <= 160 && r.display_cost.cols() <= 140);
  }

  void recoversAKnownOffsetBetweenTwoClocks() {
    // The same accelerating motion sampled at 10 Hz (odometry) and 5 Hz (RTK), the RTK clock
    // 0.237 s behind: t_rtk + 0.237 = t_odom. The window's displacement sequences are warped
    // and the mean matched difference recovers the offset with the report's sign.
    const double offset = 0.237;
    auto position = [](double t) {
      return t < 2.0 ? 0.0 : (t < 6.0 ? (t - 2.0) * (t - 2.0) : 16.0 + 8.0 * (t - 6.0));
    };
    TimedPositions odom, rtk;
    for (double t = 0; t < 30; t += 0.1)
      odom.t_s.push_back(1000 + t), odom.p.emplace_back(position(t), 0, 0);
    for (double t = 0; t < 30; t += 0.2)
      rtk.t_s.push_back(1000 + t - offset), rtk.p.emplace_back(position(t), 0, 0);
    auto wo = motionWindow(odom, {});
    auto wr = motionWindow(rtk, {});
    QVERIFY(wo && wr);
    QVERIFY(std::abs(wo->t_start_s - wr->t_start_s - offset) < 0.03);
    const auto r = dtw(wo->displacement_m, wr->displacement_m);
    double sum = 0.0;
    for (const auto& [i, j] : r.path) sum += wo->t_s[size_t(i)] - wr->t_s[size_t(j)];
    const double estimate = sum / double(r.path.size());
    QVERIFY2(std::abs(estimate - offset) < 0.06, qPrintable(QString::number(estimate)));
    QVERIFY(estimate > 0);  // the consistent sign: RTK time must move forward by the offset
  }

  void bandKeepsMemoryLinearForLongWindows() {
    std::vector<double> a(6000), b(3000);
    for (size_t i = 0; i < a.size(); ++i) a[i] = std::sqrt(double(i));
    for (size_t j = 0; j < b.size(); ++j) b[j] = std::sqrt(2.0 * double(j));
    DtwConfig config;
    config.band = 200;
    const auto r = dtw(a, b, config);
    QCOMPARE(r.path.back(), std::make_pair(5999, 2999));
    QVERIFY(r.band >= 200 && r.band < 2000);  // m·band cells, not m·n
  }

  void motionWindowNeedsMotion() {
    TimedPositions still;
    for (int i = 0; i < 100; ++i)
      still.t_s.push_back(i * 0.1), still.p.emplace_back(0, 0, 0.001 * (i % 2));
    auto w = motionWindow(still, {});
    QVERIFY(!w);
    QVERIFY(QString::fromStdString(w.error().message).contains("never moves faster than 0.50 m/s"));
  }

  void speedIsNotTakenAcrossGaps() {
    TimedPositions x;
    for (int i = 0; i < 10; ++i) x.t_s.push_back(i * 0.2), x.p.emplace_back(0, 0, 0);
    for (int i = 0; i < 50; ++i)
      x.t_s.push_back(10 + i * 0.2), x.p.emplace_back(5.0 + 0.02 * i, 0, 0);
    // The jump of 5 m across the 8 s gap must not start the window; the 0.1 m/s drift after it
    // is below the threshold.
    QVERIFY(!motionWindow(x, {}));
  }
};

QTEST_APPLESS_MAIN(TestDtw)
#include "test_dtw.moc"
