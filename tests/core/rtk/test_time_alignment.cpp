#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/rigid_align.h"
#include "io/session.h"
#include "io/tum.h"
#include "rtk/time_alignment.h"
#include "sim/survey.h"

using namespace umf;

// The whole stage on the `small` preset against the simulator's truth.
class TestTimeAlignment : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  sim::SurveyResult survey_;

 private Q_SLOTS:
  void initTestCase() {
    auto r = sim::simulateSurvey(*sim::preset("small"), {.seed = 5, .write_reference_map = false},
                                 dir_.path().toStdString());
    QVERIFY(r);
    survey_ = *r;
  }

  // A second without a sample is a dropout for a 20 Hz receiver and the normal spacing of a
  // 1 Hz one: the GP's gap tolerance follows the receiver's rate.
  void gapToleranceFollowsTheReceiverRate() {
    auto log = [](double rate_hz) {
      std::vector<io::RtkSample> rtk(50);
      for (size_t i = 0; i < rtk.size(); ++i) rtk[i].t_s = 1000.0 + double(i) / rate_hz;
      return rtk;
    };
    const rtk::GpConfig base;  // max_gap_s 0.5
    QVERIFY(std::abs(rtk::gpConfigFor(base, log(20.0)).max_gap_s - 0.075) < 1e-9);
    QVERIFY(std::abs(rtk::gpConfigFor(base, log(5.0)).max_gap_s - 0.3) < 1e-9);
    QVERIFY(std::abs(rtk::gpConfigFor(base, log(1.0)).max_gap_s - 0.75) < 1e-9);
    // At 20 Hz a query 0.3 s into a one-second dropout is in the gap.
    auto rtk = log(20.0);
    std::vector<rtk::GpSample> samples;
    for (const auto& r : rtk)
      if (r.t_s < 1001.0 || r.t_s > 1002.0)
        samples.push_back({r.t_s, Eigen::Vector3d(r.t_s - 1000.0, 0, 0), 0.015, 0.025});
    const auto p = rtk::predict(samples, {0.2, 0.03, 1.0}, {1001.3}, rtk::gpConfigFor(base, rtk));
    QVERIFY(p.front().in_gap);
  }

  void rigidAlignRecoversAKnownTransform() {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.2, 1).normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(10, -4, 2);
    std::vector<Eigen::Vector3d> src, dst;
    for (int i = 0; i < 30; ++i) {
      src.emplace_back(i, std::sin(i * 0.3) * 5, 0.1 * i);
      dst.push_back(T * src.back());
    }
    auto fit = rigidAlign(src, dst);
    QVERIFY(!fit.yaw_only);
    QVERIFY(fit.T_dst_src.isApprox(T, 1e-9));
    QVERIFY(fit.rmse_m < 1e-9);
    // Collinear points: yaw only, still exact for a pure yaw + translation.
    Eigen::Isometry3d yaw = Eigen::Isometry3d::Identity();
    yaw.linear() = Eigen::AngleAxisd(-1.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    yaw.translation() = Eigen::Vector3d(3, 2, 1);
    src.clear(), dst.clear();
    for (int i = 0; i < 30; ++i) src.emplace_back(i, 0.5 * i, 0), dst.push_back(yaw * src.back());
    fit = rigidAlign(src, dst);
    QVERIFY(fit.yaw_only);
    QVERIFY(fit.T_dst_src.isApprox(yaw, 1e-9));
  }

  void offsetsAreWithinToleranceOfTheTruth() {
    std::vector<io::Session> sessions;
    for (const auto& s : survey_.sessions) sessions.push_back(*io::loadSession(s.folder));
    const io::EnuFrame frame(*io::defaultProjectOrigin(sessions));
    for (size_t k = 0; k < sessions.size(); ++k) {
      const auto& s = sessions[k];
      const auto r = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, frame);
      QVERIFY2(r.ok, r.message.c_str());
      const double truth = survey_.sessions[k].rtk_time_offset_s;
      const double dtw_ms = 1000 * std::abs(r.offset_dtw_s - truth);
      const double refined_ms = 1000 * std::abs(r.offset_refined_s - truth);
      const double used_ms = 1000 * std::abs(r.offset_s - truth);
      qInfo(
          "%s: DTW error %.1f ms, refined %.1f ms, used %.1f ms (σ %.1f ms), RTK-to-scene "
          "RMSE %.3f m (fixed %.3f m)",
          s.info.name.c_str(), dtw_ms, refined_ms, used_ms, 1000 * r.offset_sigma_s,
          r.residual_rmse_m, r.residual_fixed_rmse_m);
      QVERIFY2(dtw_ms < 25.0, qPrintable(QString::number(dtw_ms)));
      QVERIFY2(refined_ms < 5.0, qPrintable(QString::number(refined_ms)));
      QVERIFY2(used_ms < 3.0 * 1000 * r.offset_sigma_s, qPrintable(QString::number(used_ms)));
      QVERIFY(r.residual_fixed_rmse_m < 0.12);
      QCOMPARE(r.predictions.size(), s.poses.size());
      QCOMPARE(r.cov_root.size(), s.poses.size());
      QVERIFY(r.gp.hyper.length_s > 0);
      // The self-check passes on clean data, the start-up estimate is kept, the pooled fit
      // over the whole flight agrees with it, and the σ covers their disagreement.
      QVERIFY2(!r.check.suspect, r.check.reason.c_str());
      QVERIFY2(r.check.ratio < 5.0, qPrintable(QString::number(r.check.ratio)));
      QVERIFY(!r.rejected);
      QCOMPARE(r.clock.chosen, std::string("startup_refined"));
      QVERIFY(r.clock.pooled.segments >= 2);
      const auto pooled = std::find_if(r.clock.candidates.begin(), r.clock.candidates.end(),
                                       [](const auto& k) { return k.source == "pooled"; });
      QVERIFY(pooled != r.clock.candidates.end());
      QVERIFY2(std::abs(pooled->offset_s - truth) < 0.015,
               qPrintable(QString::number(pooled->offset_s - truth)));
      QVERIFY(r.offset_sigma_s >= 0.5 * std::abs(pooled->offset_s - r.offset_s));
      QVERIFY(r.offset_sigma_s >= 0.002 && r.offset_sigma_s < 0.02);
      QVERIFY(r.clock.candidates.size() >= 4);
    }
  }

  // RTK logging that starts 25 s into the flight misses the take-off: the start-up DTW pairs
  // the wrong motion (21 s off, measured), the whole-flight correlation finds the offset.
  void rtkThatMissesTheTakeOffIsFoundOverTheWholeFlight() {
    auto s = *io::loadSession(survey_.sessions[0].folder);
    const double t0 = s.rtk.front().t_s;
    std::erase_if(s.rtk, [&](const io::RtkSample& x) { return x.t_s < t0 + 25.0; });
    const io::EnuFrame frame(s.rtk.front().position);
    const auto r = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, frame);
    QVERIFY2(r.ok, r.message.c_str());
    const double truth = survey_.sessions[0].rtk_time_offset_s;
    qInfo("late RTK: start-up error %.3f s, used %.1f ms (%s)", r.offset_refined_s - truth,
          1000 * (r.offset_s - truth), r.clock.chosen.c_str());
    QVERIFY(std::abs(r.offset_refined_s - truth) > 1.0);  // the start-up estimate fails …
    QVERIFY2(std::abs(r.offset_s - truth) < 0.02, qPrintable(QString::number(r.offset_s - truth)));
    // … and the whole flight overrides it (the pooled fit, or where the fixed RTK left after
    // 25 s holds fewer than three of its segments, the whole-flight fit with it as a check).
    QVERIFY2(r.clock.chosen.rfind("startup", 0) != 0, r.clock.chosen.c_str());
    QVERIFY(r.clock.chosen == "pooled" || r.clock.pooled.segments < 3);
    QVERIFY2(std::abs(r.offset_s - truth) < 3.0 * r.offset_sigma_s,
             qPrintable(QString::number(r.offset_sigma_s)));
    QVERIFY(!r.check.suspect && !r.rejected);
  }

  // A clock 41.3 s off (another epoch, a wrong leap-second count) is inside the search range.
  void aClockFarOffIsFoundInsideTheSearchRange() {
    auto s = *io::loadSession(survey_.sessions[2].folder);
    for (auto& x : s.rtk) x.t_s += 41.3;
    const auto r =
        rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, io::EnuFrame(s.rtk.front().position));
    QVERIFY(r.ok);
    const double truth = survey_.sessions[2].rtk_time_offset_s - 41.3;
    QVERIFY2(std::abs(r.offset_s - truth) < 0.01, qPrintable(QString::number(r.offset_s - truth)));
  }

  // An offset one second wrong (as if the estimator had failed) misses the RTK by metres in
  // every turn: the self-check makes it suspect and names the figure.
  void aWrongOffsetFailsTheSelfCheck() {
    const auto s = *io::loadSession(survey_.sessions[1].folder);
    rtk::TimeAlignmentConfig config;
    config.estimate_offset = false;
    config.nominal_offset_s = survey_.sessions[1].rtk_time_offset_s + 1.0;
    const auto r = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk},
                                        io::EnuFrame(s.rtk.front().position), config);
    QVERIFY(r.ok);
    qInfo("1 s wrong: %s", r.check.reason.c_str());
    QVERIFY(r.check.suspect);
    QVERIFY(r.check.ratio > 20.0);
    QVERIFY(QString::fromStdString(r.check.reason).contains("reported σ"));
    QVERIFY(!r.rejected);  // a given offset is the user's: flagged, not rejected
  }

  // A receiver that claims RTK-fixed while its positions wander by metres (a wrong antenna
  // set-up, a corrupted log) fits no clock offset: rejected, after the wide search.
  void rtkThatWandersWhileClaimingFixIsRejected() {
    auto s = *io::loadSession(survey_.sessions[0].folder);
    const io::EnuFrame frame(s.rtk.front().position);
    for (auto& x : s.rtk) {
      Eigen::Vector3d p = frame.toEnu(x.position);
      p.x() += 3.0 * std::sin(2 * M_PI * x.t_s / 9.0);
      p.y() += 2.0 * std::cos(2 * M_PI * x.t_s / 13.0);
      x.position = frame.toGeodetic(p);
    }
    const auto r = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, frame);
    QVERIFY(r.ok);
    qInfo("wandering RTK: %s", r.message.c_str());
    QVERIFY(r.check.suspect);
    QVERIFY(r.rejected);
    QVERIFY(!r.usable());
    QVERIFY(r.clock.retried_wide);
    QVERIFY(QString::fromStdString(r.message).contains("RTK rejected"));
  }

  void rawTimestampsAreKeptWhenAskedTo() {
    const auto s = *io::loadSession(survey_.sessions[0].folder);
    rtk::TimeAlignmentConfig config;
    config.estimate_offset = false;
    const auto r = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk},
                                        io::EnuFrame(s.rtk.front().position), config);
    QVERIFY(r.ok);
    QCOMPARE(r.offset_s, 0.0);
    // With an 18 s clock error the RTK-to-scene fit is far worse.
    QVERIFY(r.residual_rmse_m > 1.0);
  }

  // The RTK stage reuses the scene graph's own-frame alignment, moved into the root frame:
  // the same as aligning the moved poses again (the offset and GP do not see the frame).
  void aResultMovesWithItsFrame() {
    const auto s = *io::loadSession(survey_.sessions[1].folder);
    const io::EnuFrame frame(*io::defaultProjectOrigin({s}));
    const auto own = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, frame);
    QVERIFY2(own.ok, own.message.c_str());
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(250, -40, 12);
    Trajectory moved = s.poses;
    for (auto& p : moved) p.T_world_body = T * p.T_world_body;
    const auto again = rtk::alignSessionRtk({s.info.name, moved, s.rtk}, frame);
    const auto reframed = rtk::reframeRtk(own, T);
    QVERIFY(again.ok && reframed.ok);
    QCOMPARE(reframed.offset_s, again.offset_s);
    QVERIFY((reframed.T_root_enu.matrix() - again.T_root_enu.matrix()).norm() < 1e-6);
    double worst_mean = 0.0, worst_cov = 0.0;
    for (size_t i = 0; i < again.mean_root.size(); ++i) {
      worst_mean = std::max(worst_mean, (reframed.mean_root[i] - again.mean_root[i]).norm());
      worst_cov = std::max(worst_cov, (reframed.cov_root[i] - again.cov_root[i]).norm());
    }
    QVERIFY2(worst_mean < 1e-6, std::to_string(worst_mean).c_str());
    QVERIFY2(worst_cov < 1e-9, std::to_string(worst_cov).c_str());
  }

  void noRtkIsAReportedResultNotACrash() {
    const auto r = rtk::alignSessionRtk({"empty", {}, {}}, io::EnuFrame(io::Geodetic{}));
    QVERIFY(!r.ok);
    QVERIFY(QString::fromStdString(r.message).contains("LiDAR-only"));
  }
};

QTEST_APPLESS_MAIN(TestTimeAlignment)
#include "test_time_alignment.moc"
