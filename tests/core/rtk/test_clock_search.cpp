// The whole-flight clock search's pieces on synthetic timelines with a known answer, and the
// overlap check's flags on a hand-made overlap table.
#include <QtTest>
#include <cmath>
#include <random>

#include "pipeline/overlap_check.h"
#include "rtk/clock_search.h"

using namespace umf;

namespace {

// A lawn-mower flight: 60 m strips at 8 m/s joined by 15 m radius turns, sampled at `rate` Hz
// from `t0`, the timeline's clock reading `clock_shift` more than the flight's.
rtk::TimedPositions lawnMower(double rate, double t0, double duration, double clock_shift,
                              const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  rtk::TimedPositions line;
  const double v = 8.0, strip = 60.0, r = 15.0, turn = M_PI * r;
  for (double t = t0; t <= t0 + duration; t += 1.0 / rate) {
    double s = std::max(0.0, t - 1005.0) * v;  // take-off at 1000 s, hover for 5 s
    const double period = strip + turn;
    const int k = int(s / period);
    s -= k * period;
    const double y0 = 2 * r * k, dir = (k % 2 == 0) ? 1.0 : -1.0;
    const double x_start = (k % 2 == 0) ? 0.0 : strip;
    Eigen::Vector3d p;
    if (s < strip) {
      p = {x_start + dir * s, y0, 50.0};
    } else {
      const double a = (s - strip) / r;  // angle along the turn
      const double cx = x_start + dir * strip;
      p = {cx + dir * r * std::sin(a), y0 + r - r * std::cos(a), 50.0};
    }
    line.t_s.push_back(t + clock_shift);
    line.p.push_back(R * p);
  }
  return line;
}

// `n` sessions named flight-01, flight-02, …, for the overlap check's messages.
std::vector<io::Session> namedSessions(int n) {
  std::vector<io::Session> sessions(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s) sessions[size_t(s)].info.name = "flight-0" + std::to_string(s + 1);
  return sessions;
}

}  // namespace

class TestClockSearch : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  // RTK on a clock 12.3 s behind, in a frame turned by 70°: the profiles ignore the frame and
  // the correlation peaks at the offset.
  void correlationFindsAShiftedClock() {
    const auto odom = lawnMower(10.0, 1000.0, 120.0, 0.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto rtk = lawnMower(5.0, 990.0, 140.0, -12.3, R);  // t_rtk + 12.3 = t_odometry
    const auto po = rtk::motionProfile(odom, 0.1, 1.0), pr = rtk::motionProfile(rtk, 0.1, 1.0);
    const auto peaks = rtk::correlationPeaks(po, pr, 0.0, 60.0, 3);
    QVERIFY(!peaks.empty());
    QVERIFY2(std::abs(peaks[0].offset_s - 12.3) < 0.11,
             qPrintable(QString::number(peaks[0].offset_s)));
    QVERIFY(peaks[0].correlation > 0.9);
    for (size_t k = 1; k < peaks.size(); ++k) QVERIFY(peaks[k].correlation < peaks[0].correlation);
  }

  // The scored fit is zero at the true offset and grows with the offset error.
  void theLocalFitScoreHasItsMinimumAtTheTruth() {
    const auto odom = lawnMower(10.0, 1000.0, 120.0, 0.0);
    const auto rtk = lawnMower(10.0, 990.0, 140.0, -12.3);
    const std::vector<char> fixed(rtk.t_s.size(), 1);
    const double at_truth = rtk::interpolatedFit(odom, rtk, fixed, 12.3, 60.0, 1.0).score_m;
    const double off_100ms = rtk::interpolatedFit(odom, rtk, fixed, 12.4, 60.0, 1.0).score_m;
    const double off_1s = rtk::interpolatedFit(odom, rtk, fixed, 13.3, 60.0, 1.0).score_m;
    QVERIFY2(at_truth < 0.01, qPrintable(QString::number(at_truth)));
    QVERIFY(off_100ms > 5 * at_truth + 0.05);
    QVERIFY(off_1s > off_100ms);
  }

  // On a lawn-mower two strips later is the same shape, so an offset one period off fits as
  // well wherever both hold. Float epochs (decimetres of scatter) on the first strips, and the
  // offset that pairs the odometry with later strips scores better on all pairs (the island
  // preset's flight-04, 78 s off, measured); on the fixed pairs alone the truth wins.
  void floatEpochsDoNotDrawTheScoreToAWrongPeriod() {
    const double period = 2 * (60.0 + M_PI * 15.0) / 8.0;
    const auto odom = lawnMower(10.0, 1010.0, 180.0, 0.0);
    auto rtk = lawnMower(5.0, 1002.3, 240.0, -12.3);
    std::vector<char> fixed(rtk.t_s.size(), 1);
    std::mt19937 random(7);
    std::normal_distribution<double> scatter(0.0, 0.4);
    for (size_t i = 0; i < rtk.t_s.size(); ++i)
      if (rtk.t_s[i] + 12.3 < 1060.0) {
        fixed[i] = 0;
        rtk.p[i] += Eigen::Vector3d(scatter(random), scatter(random), scatter(random));
      }
    const double truth = 12.3, wrong = 12.3 - 2 * period;
    auto score = [&](double offset, bool fixed_only) {
      return rtk::interpolatedFit(odom, rtk, fixed, offset, 60.0, 1.0, 0.2, fixed_only).score_m;
    };
    qInfo("all pairs: truth %.3f m, two strips off %.3f m; fixed pairs: %.3f m, %.3f m",
          score(truth, false), score(wrong, false), score(truth, true), score(wrong, true));
    QVERIFY(score(wrong, false) < score(truth, false));  // the trap
    QVERIFY(score(truth, true) < 0.01);
    QVERIFY(score(truth, true) <= score(wrong, true));
  }

  // Jerk peaks: the take-off and each turn's entry or exit.
  void excitationWindowsSitOnTheTurns() {
    const auto odom = lawnMower(10.0, 1000.0, 120.0, 0.0);
    const auto centres = rtk::excitationCentres(rtk::motionProfile(odom, 0.1, 1.0), 0.5, 5.0, 16);
    QVERIFY(centres.size() >= 4);
    // Take-off at 5 s; the first turn from 5 s + 60 m / 8 m/s = 12.5 s to 18.4 s.
    bool take_off = false, turn = false;
    for (double c : centres) {
      take_off = take_off || std::abs(c - 1005.0) < 2.0;
      turn = turn || std::abs(c - 1012.5) < 1.0 || std::abs(c - 1018.4) < 1.0;
    }
    QVERIFY(take_off);
    QVERIFY(turn);
  }

  void robustSpreadIgnoresOneOutlier() {
    double median = 0, spread = 0;
    rtk::robustSpread({1.0, 1.1, 0.9, 1.05, 0.95, 40.0}, median, spread);
    QVERIFY(std::abs(median - 1.0) < 0.06);
    QVERIFY(spread < 0.2);
  }

  // A similarity plus a drift that grows linearly leaves no residual; a 20 ms shift of the
  // clock over a turn does, growing with its square.
  void driftFreeFitSeparatesDriftFromAClockError() {
    const auto truth = lawnMower(10.0, 1010.0, 20.0, 0.0);  // a strip and its turn
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d drift_rate(0.02, -0.015, 0.01);  // m/s
    std::vector<Eigen::Vector3d> drifted;
    for (size_t i = 0; i < truth.p.size(); ++i)
      drifted.push_back(1.01 * R * truth.p[i] + Eigen::Vector3d(5, -3, 2) +
                        drift_rate * (truth.t_s[i] - 1010.0));
    const double clean = rtk::driftFreeSquares(drifted, truth.p, truth.t_s);
    qInfo("no shift: RMS %.6f m", std::sqrt(clean / truth.p.size()));
    QVERIFY(clean < 1e-8);
    double previous = 0.0;
    for (double shift : {0.01, 0.02, 0.04}) {
      const auto late = lawnMower(10.0, 1010.0 - shift, 20.0, shift);
      const double squares = rtk::driftFreeSquares(drifted, late.p, truth.t_s);
      qInfo("shift %.0f ms: RMS %.4f m", shift * 1e3, std::sqrt(squares / truth.p.size()));
      QVERIFY(squares > 3.5 * previous && squares > 1e-4);  // grows as the shift squared
      previous = squares;
    }
  }

  // A velocity bias that changes over the segment (a drift quadratic in time, as the odometry
  // drifts at several times the presets' rate): the degree-2 fit leaves no residual where the
  // degree-1 fit does, and a clock shift still survives the degree-2 fit.
  void aChangingDriftIsNotTakenForAClockError() {
    const auto truth = lawnMower(10.0, 1010.0, 20.0, 0.0);
    const Eigen::Vector3d drift_rate(0.02, -0.015, 0.01), drift_change(0.004, 0.003, -0.002);
    std::vector<Eigen::Vector3d> drifted;
    for (size_t i = 0; i < truth.p.size(); ++i) {
      const double t = truth.t_s[i] - 1010.0;
      drifted.push_back(truth.p[i] + drift_rate * t + drift_change * t * t);
    }
    const double linear = rtk::driftFreeSquares(drifted, truth.p, truth.t_s, 1);
    const double quadratic = rtk::driftFreeSquares(drifted, truth.p, truth.t_s, 2);
    const auto late = lawnMower(10.0, 1010.0 - 0.02, 20.0, 0.02);
    const double shifted = rtk::driftFreeSquares(drifted, late.p, truth.t_s, 2);
    const double n = double(truth.p.size());
    qInfo("changing drift: RMS %.4f m (degree 1), %.6f m (degree 2), %.4f m shifted by 20 ms",
          std::sqrt(linear / n), std::sqrt(quadratic / n), std::sqrt(shifted / n));
    QVERIFY(quadratic < 1e-8);
    QVERIFY(linear > 1e-2 * n);  // over 0.1 m RMS left by the degree-1 fit
    QVERIFY(shifted > 1e-4 * n);
  }

  // A pair metres apart and a large overlap without a loop become flags naming the pair; a
  // small overlap is not judged.
  void overlapFlagsNameThePair() {
    const auto sessions = namedSessions(3);
    pipeline::RunResult run;
    graph::Loop loop;
    loop.session_a = 0, loop.session_b = 1, loop.accepted = true;
    run.scene_graph.loops.push_back(loop);
    std::vector<eval::PairOverlap> pairs(3);
    pairs[0].session_a = 0, pairs[0].session_b = 1, pairs[0].overlap_area_m2 = 5000;
    pairs[0].dz_abs_p95_m = 2.4;  // metres apart
    pairs[1].session_a = 0, pairs[1].session_b = 2, pairs[1].overlap_area_m2 = 20000;
    pairs[1].dz_abs_p95_m = 0.05;  // agree, but no loop
    pairs[2].session_a = 1, pairs[2].session_b = 2, pairs[2].overlap_area_m2 = 800;
    pairs[2].dz_abs_p95_m = 3.0;  // too small to judge
    const auto flags = pipeline::overlapFlags(sessions, run, pairs, {}, pipeline::Stage::Export);
    QCOMPARE(flags.size(), size_t(2));
    QCOMPARE(flags[0].code, std::string("overlap_disagreement"));
    QCOMPARE(flags[0].session, 0);
    QCOMPARE(flags[0].other_session, 1);
    QCOMPARE(flags[0].figure, 2.4);
    QVERIFY(QString::fromStdString(flags[0].message).contains("flight-02"));
    QCOMPARE(flags[1].code, std::string("overlap_without_loop"));
    QCOMPARE(flags[1].other_session, 2);
    QVERIFY(QString::fromStdString(flags[1].message).contains("20000 m²"));
    // Hand-made overlaps carry no covered areas: the message gives no share then.
    QVERIFY(!QString::fromStdString(flags[1].message).contains("of the smaller"));
  }

  // Below the area threshold, a pair without a loop is still a warning when it shares a large
  // part of the smaller session's covered area; a small share of large flights is not.
  void overlapShareWithoutLoopIsFlagged() {
    const auto sessions = namedSessions(3);
    pipeline::RunResult run;
    std::vector<eval::PairOverlap> pairs(2);
    pairs[0].session_a = 0, pairs[0].session_b = 1, pairs[0].overlap_area_m2 = 5800;
    pairs[0].area_a_m2 = 38268, pairs[0].area_b_m2 = 35796;  // 16 % of the smaller
    pairs[1].session_a = 0, pairs[1].session_b = 2, pairs[1].overlap_area_m2 = 5800;
    pairs[1].area_a_m2 = 38268, pairs[1].area_b_m2 = 90000;  // 15.2 % of the smaller …
    pipeline::OverlapCheckConfig config;
    config.unlinked_share = 0.155;  // … under a stricter share
    const auto flags =
        pipeline::overlapFlags(sessions, run, pairs, config, pipeline::Stage::Export);
    QCOMPARE(flags.size(), size_t(1));
    QCOMPARE(flags[0].code, std::string("overlap_without_loop"));
    QCOMPARE(flags[0].session, 0);
    QCOMPARE(flags[0].other_session, 1);
    QCOMPARE(flags[0].figure, 5800.0);
    QVERIFY(QString::fromStdString(flags[0].message).contains("(16 % of the smaller)"));
    // The default share (15 %) takes the second pair too.
    QCOMPARE(pipeline::overlapFlags(sessions, run, pairs, {}, pipeline::Stage::Export).size(),
             size_t(2));
  }
};

QTEST_APPLESS_MAIN(TestClockSearch)
#include "test_clock_search.moc"
