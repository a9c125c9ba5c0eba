// One session of four made wrong on purpose — its clock offset seconds off, or its RTK biased
// by metres — against the clean run on the same scene graph (`small`, seed 5): the other
// sessions stay as good as they were, the faulty one ends near the truth or is flagged, and
// report.json names it. A user may keep a rejected session's RTK.
#include <QTemporaryDir>
#include <QtTest>
#include <nlohmann/json.hpp>

#include "eval/ground_truth.h"
#include "eval/trajectory_eval.h"
#include "io/session.h"
#include "pipeline/report_json.h"
#include "pipeline/run.h"
#include "pipeline/scene_problem.h"
#include "sim/presets.h"
#include "sim/survey.h"

using namespace umf;

constexpr double kInjectedClockErrorS = 0.02;

class TestRobustness : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::vector<io::Session> sessions_;
  std::vector<eval::GroundTruth> truth_;
  graph::SceneGraphResult scene_graph_;
  std::vector<double> clean_ate_;

  struct Outcome {
    pipeline::RunResult run;
    std::vector<double> ate_m;  ///< per session, against the truth
  };

  Outcome runWith(const std::vector<io::Session>& sessions, pipeline::RunOptions options) {
    // The clean scene graph's loops; the RTK stage aligns the (corrupted) RTK afresh.
    options.precomputed_scene_graph = &scene_graph_;
    options.until = pipeline::Stage::Coarse;
    auto r = pipeline::runPipeline(sessions, options);
    if (!r) qFatal("run: %s", r.error().describe().c_str());
    Outcome out{std::move(*r), {}};
    for (size_t s = 0; s < sessions.size(); ++s) {
      const auto T =
          eval::enuToEnu(io::EnuFrame(truth_[s].enu_origin), io::EnuFrame(out.run.origin));
      Trajectory truth = truth_[s].poses;
      for (auto& p : truth) p.T_world_body = T * p.T_world_body;
      out.ate_m.push_back(eval::trajectoryError({out.run.coarse_poses[s]}, {truth}).ate_m);
    }
    return out;
  }

  // RTK positions of session s moved by a constant ENU vector (a wrong base station, a datum
  // mix-up): each session's own fit cannot see it, only the loops to the others can.
  std::vector<io::Session> withBias(int s, const Eigen::Vector3d& bias) {
    auto sessions = sessions_;
    const io::EnuFrame frame(sessions[size_t(s)].rtk.front().position);
    for (auto& x : sessions[size_t(s)].rtk)
      x.position = frame.toGeodetic(frame.toEnu(x.position) + bias);
    return sessions;
  }

  bool flagged(const Outcome& o, int s) {
    const std::string status = pipeline::rtkStatus(o.run, s);
    return status != "ok" && !o.run.flagsOf(s).empty();
  }

  // The others within 1.5× of the clean run (plus 1 cm, the clean figures are centimetres), the
  // faulty session within 0.3 m or flagged, and report.json naming it.
  void checkContained(const Outcome& o, int faulty, const char* what) {
    for (size_t s = 0; s < o.ate_m.size(); ++s)
      qInfo("%s: session %zu ATE %.3f m (clean %.3f m), status %s", what, s, o.ate_m[s],
            clean_ate_[s], pipeline::rtkStatus(o.run, int(s)).c_str());
    for (const auto& c : o.run.scenes[0].consistency)
      qInfo("  session %d: %zu inter loops off by %.3f m (median), RTK %.2f σ RMS", c.session,
            c.inter_loops, c.loop_error_m, c.rtk_whitened_rms);
    for (size_t s = 0; s < o.ate_m.size(); ++s)
      if (int(s) != faulty)
        QVERIFY2(o.ate_m[s] <= 1.5 * clean_ate_[s] + 0.01,
                 qPrintable(QString("%1: session %2 %3 m").arg(what).arg(s).arg(o.ate_m[s])));
    QVERIFY2(o.ate_m[size_t(faulty)] < 0.3 || flagged(o, faulty),
             qPrintable(QString("%1: %2 m, unflagged").arg(what).arg(o.ate_m[size_t(faulty)])));
    if (flagged(o, faulty)) {
      const auto report = nlohmann::json::parse(pipeline::reportJson(sessions_, o.run, "enu", 0));
      bool named = false;
      for (const auto& f : report["flags"])
        named = named || f["session"] == sessions_[size_t(faulty)].info.name;
      QVERIFY(named);
      QCOMPARE(report["sessions"][size_t(faulty)]["rtk_status"],
               pipeline::rtkStatus(o.run, faulty));
    }
  }

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    sim::SurveyOptions options;
    options.seed = 5, options.sessions = 4, options.write_reference_map = false;
    auto survey = sim::simulateSurvey(*sim::preset("small"), options, dir_.path().toStdString());
    QVERIFY(survey);
    for (const auto& s : survey->sessions) {
      sessions_.push_back(*io::loadSession(s.folder));
      truth_.push_back(*eval::readGroundTruth(s.folder));
    }
    auto sg = graph::buildSceneGraph(sessions_);
    QVERIFY(sg);
    scene_graph_ = std::move(*sg);
    const auto clean = runWith(sessions_, {});
    clean_ate_ = clean.ate_m;
    for (size_t s = 0; s < sessions_.size(); ++s) {
      QVERIFY(clean_ate_[s] < 0.1);
      QCOMPARE(pipeline::rtkStatus(clean.run, int(s)), std::string("ok"));
    }
    QVERIFY2(clean.run.flags.empty(),
             clean.run.flags.empty() ? "" : clean.run.flags.front().message.c_str());
  }

  void aWrongClockOffsetIsContained_data() {
    QTest::addColumn<double>("error_s");
    for (double e : {0.5, 1.0, 3.0, 10.0}) QTest::newRow(qPrintable(QString::number(e))) << e;
  }
  void aWrongClockOffsetIsContained() {
    QFETCH(double, error_s);
    pipeline::RunOptions options;
    options.injected_clock_error_s[1] = error_s;
    const auto o = runWith(sessions_, options);
    checkContained(o, 1, qPrintable(QString("clock +%1 s").arg(error_s)));
  }

  void anRtkBiasIsContained_data() {
    QTest::addColumn<double>("bias_m");
    for (double b : {1.0, 5.0, 20.0}) QTest::newRow(qPrintable(QString::number(b))) << b;
  }
  void anRtkBiasIsContained() {
    QFETCH(double, bias_m);
    const Eigen::Vector3d bias(bias_m * 0.8, bias_m * 0.6, 0.0);
    const auto o = runWith(withBias(2, bias), {});
    checkContained(o, 2, qPrintable(QString("bias %1 m").arg(bias_m)));
    // The offset is measured and taken off: the session keeps its RTK's shape.
    QCOMPARE(pipeline::rtkStatus(o.run, 2), std::string("rtk_bias_corrected"));
    QVERIFY((o.run.rtk_bias_by_coarse.at(2) - bias).norm() < 0.2);
    QVERIFY2(o.ate_m[2] < 0.1, qPrintable(QString::number(o.ate_m[2])));
    // Both steps are on the session's record: its loops broke, then the offset came off.
    const pipeline::Flag *broke = nullptr, *corrected = nullptr;
    for (const auto* f : o.run.flagsOf(2)) {
      if (f->code == "rtk_loop_disagreement") broke = f;
      if (f->code == "rtk_bias_corrected") corrected = f;
    }
    QVERIFY(broke && corrected);
    QVERIFY(broke->figure > pipeline::kMinLoopDisagreementM && broke->unit == "m");
    QVERIFY(std::abs(corrected->figure - bias_m) < 0.2);
  }

  // With the clock offset given rather than estimated (raw timestamps, no time alignment)
  // nothing can be retried: a session whose RTK then misses its odometry on fixed epochs is
  // flagged rtk_suspect, with the misfit in σ as the figure, and keeps its RTK.
  void aMisfitWithAGivenOffsetIsSuspect() {
    pipeline::RunOptions options;
    options.time_alignment = false;  // the sessions' clocks are seconds apart: 0 s is wrong
    const auto o = runWith(sessions_, options);
    int suspect = 0;
    for (int s = 0; s < int(sessions_.size()); ++s)
      for (const auto* f : o.run.flagsOf(s))
        if (f->code == "rtk_suspect") {
          ++suspect;
          QVERIFY(f->figure > 5.0 && f->unit == "σ");
          QCOMPARE(pipeline::rtkStatus(o.run, s), std::string("suspect"));
        }
    QVERIFY2(suspect == int(sessions_.size()), qPrintable(QString::number(suspect)));
  }

  // A clock offset the flight does not pin down (its pooled σ over the limit) is flagged on
  // its session, with the σ as the figure; here the limit is set under the 2 ms floor.
  void anUncertainClockOffsetIsFlagged() {
    pipeline::RunOptions options;
    options.rtk.clock.max_offset_sigma_s = 0.001;
    const auto o = runWith(sessions_, options);
    for (int s = 0; s < int(sessions_.size()); ++s) {
      const pipeline::Flag* flag = nullptr;
      for (const auto* f : o.run.flagsOf(s))
        if (f->code == "clock_offset_uncertain") flag = f;
      QVERIFY2(flag, qPrintable(QString("session %1").arg(s)));
      QVERIFY(flag->figure >= 2.0 && flag->unit == "ms");
      QVERIFY(QString::fromStdString(flag->message)
                  .startsWith(QString::fromStdString(sessions_[size_t(s)].info.name)));
      QVERIFY(o.run.rtk[size_t(s)].usable());  // weighted by its σ, not left out
    }
  }

  // Session 1's offset pushed by a few tens of ms (less than the self-check rejects) and every
  // offset declared uncertain: the coarse graph corrects it with the poses, so that the map
  // uses an offset nearer the truth than the RTK stage's, and the session ends as near the
  // truth as on the clean run.
  void theCoarseGraphCorrectsAnUncertainOffset() {
    pipeline::RunOptions options;
    options.rtk.clock.max_offset_sigma_s = 0.001;
    options.injected_clock_error_s[1] = kInjectedClockErrorS;
    const auto o = runWith(sessions_, options);
    const auto& a = o.run.rtk[1];
    qInfo("session 1: usable %d, uncertain %d, check ratio %.1f", a.usable(), a.offset_uncertain,
          a.check.ratio);
    QVERIFY(a.usable() && a.offset_uncertain);
    QVERIFY(o.run.clock_corrections_by_coarse.count(1));
    const double before = std::abs(a.offset_s - truth_[1].rtk_time_offset_s);
    const double after = std::abs(o.run.finalClockOffset(1) - truth_[1].rtk_time_offset_s);
    qInfo(
        "session 1: offset %.1f ms off after the RTK stage, %.1f ms after the coarse graph; "
        "ATE %.3f m (clean %.3f m)",
        1e3 * before, 1e3 * after, o.ate_m[1], clean_ate_[1]);
    QVERIFY(before > 0.8 * kInjectedClockErrorS);
    QVERIFY(after < 0.4 * before);
    QVERIFY(o.ate_m[1] < 1.5 * clean_ate_[1] + 0.01);
  }

  // Session 2's RTK falls back to float (metres of wander, σ 0.3 m) from 40 % of its flight on,
  // and none of its loops there is kept: that stretch is held by its odometry alone, which is
  // what the run must say — on the session, from where the fixed RTK ended, with the figure.
  void aStretchHeldByNothingIsFlagged() {
    auto sessions = sessions_;
    auto& rtk = sessions[2].rtk;
    const double t_float = rtk.front().t_s + 0.4 * (rtk.back().t_s - rtk.front().t_s);
    const io::EnuFrame frame(rtk.front().position);
    for (auto& x : rtk)
      if (x.t_s >= t_float) {
        x.fix = io::FixType::RtkFloat, x.sigma_h_m = 0.3, x.sigma_v_m = 0.5;
        const Eigen::Vector3d wander(0.8 * std::sin((x.t_s - t_float) / 15.0), 0.0, 0.0);
        x.position = frame.toGeodetic(frame.toEnu(x.position) + wander);
      }
    const double odometry_float_start =
        sessions[2].poses.front().t_s +
        0.4 * (sessions[2].poses.back().t_s - sessions[2].poses.front().t_s);
    pipeline::RunOptions options;
    for (const auto& l : scene_graph_.loops) {
      const double t = l.session_a == 2 ? l.time_a : l.session_b == 2 ? l.time_b : -1.0;
      if (t > odometry_float_start - 5.0)
        options.loop_overrides.push_back({l.session_a, l.session_b, l.time_a, l.time_b, false});
    }
    const auto o = runWith(sessions, options);
    const pipeline::Flag* flag = nullptr;
    for (const auto* f : o.run.flagsOf(2))
      if (f->code == "weakly_held") flag = f;
    qInfo("session 2: ATE %.3f m; %s", o.ate_m[2], flag ? flag->message.c_str() : "no flag");
    QVERIFY(flag);
    QVERIFY(flag->figure > options.max_unheld_error_m && flag->unit == "m");
    QVERIFY(QString::fromStdString(flag->message)
                .startsWith(QString::fromStdString(sessions_[2].info.name)));
    const auto& spans = o.run.unheld_spans[2];
    const auto worst = std::max_element(spans.begin(), spans.end(), [](auto& a, auto& b) {
      return a.predicted_error_m < b.predicted_error_m;
    });
    QVERIFY(worst != spans.end());
    QVERIFY2(std::abs(worst->start_s - odometry_float_start) < 6.0 && !worst->bridged,
             qPrintable(QString("span %1–%2 s").arg(worst->start_s).arg(worst->end_s)));
    const auto report = nlohmann::json::parse(pipeline::reportJson(sessions, o.run, "enu", 0));
    QVERIFY(!report["sessions"][2]["unheld_spans"].empty());
    QCOMPARE(report["sessions"][2]["unheld_spans"][0]["predicted_error_m"].get<double>(),
             worst->predicted_error_m);
  }

  // The user keeps the rejected RTK: the status says so and the coarse graph uses it again.
  void aRejectedRtkCanBeForcedIn() {
    pipeline::RunOptions options;
    options.injected_clock_error_s[1] = 3.0;
    const auto rejected = runWith(sessions_, options);
    QCOMPARE(pipeline::rtkStatus(rejected.run, 1), std::string("rtk_rejected"));
    QVERIFY(!rejected.run.rtk[1].usable());
    options.forced_rtk_sessions = {1};
    const auto forced = runWith(sessions_, options);
    QCOMPARE(pipeline::rtkStatus(forced.run, 1), std::string("rtk_forced"));
    QVERIFY(forced.run.rtk[1].usable());
    bool flag = false;
    for (const auto* f : forced.run.flagsOf(1)) flag = flag || f->code == "rtk_forced";
    QVERIFY(flag);
  }
};

QTEST_APPLESS_MAIN(TestRobustness)
#include "test_robustness.moc"
