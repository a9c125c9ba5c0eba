// Cancel as the engineer presses it: the status bar's Cancel button at moments spread over the
// scene graph (keyframes, place recognition, ICP, the RTK prior) and the fine stage of `small`.
// The worker must be idle within two seconds each time, the stage that was cancelled leaves no
// partial result, and the stages finished before are kept. (bench-cancel measures the same
// at random moments per stage for the benchmark table.)
#include <QStandardPaths>
#include <QToolButton>
#include <QtTest>
#include <algorithm>
#include <chrono>

#include "support/gui_test.h"
#include "support/small_project.h"
#include "ui/engine_controller.h"
#include "ui/main_window.h"
#include "ui/pipeline_controller.h"

using namespace umf;
using namespace umf::ui;
using pipeline::Stage;

namespace {
constexpr int kStageTimeoutMs = 240000;
}  // namespace

class TestCancel : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString project_path_;
  std::vector<double> latencies_s_;
  /// Press to the job's return on the worker (the GUI's redraw of the kept state excluded).
  std::vector<double> worker_latencies_s_;

  static Stage reachedStage(const MainWindow& w) {
    const auto snap = w.pipeline()->snapshot();
    return snap ? snap->reached : Stage::Import;
  }

  // Starts `stage`, presses Cancel after `after_ms`, and returns the seconds until the engine is
  // idle again (negative when the stage ended before the press).
  double cancelAfter(MainWindow& w, Stage stage, int after_ms) {
    auto* cancel = w.findChild<QToolButton*>(QStringLiteral("cancel"));
    if (!cancel || !w.pipeline()->runStage(stage)) return -2.0;
    QTest::qWait(after_ms);
    if (!w.engine()->busy()) return -1.0;
    const auto pressed = std::chrono::steady_clock::now();
    QTest::mouseClick(cancel, Qt::LeftButton);
    while (w.engine()->busy()) QTest::qWait(5);
    const double latency =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - pressed).count();
    const double worker =
        std::chrono::duration<double>(w.engine()->lastJobReturned() - pressed).count();
    worker_latencies_s_.push_back(std::max(0.0, worker));  // < 0: it ended as it was pressed
    qInfo("%s cancelled after %d ms: worker idle %.3f s later, GUI idle (state shown) %.3f s",
          pipeline::stageName(stage), after_ms, worker, latency);
    return latency;
  }

 private Q_SLOTS:
  void initTestCase() {
    test::isolateGuiTest(QStringLiteral("test_cancel"));
    QVERIFY(dir_.isValid());
    std::string error;
    project_path_ = test::makeSmallProject(dir_.path(), error);
    QVERIFY2(!project_path_.isEmpty(), error.c_str());
  }

  void cancelStopsEveryStageAndKeepsTheFinishedOnes() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openProject(project_path_);
    QTRY_VERIFY_WITH_TIMEOUT(w.workspace() != nullptr && !w.engine()->busy(), kStageTimeoutMs);

    // The scene graph: the keyframes' submaps and descriptors, retrieval, ICP, the RTK prior.
    for (int after_ms : {1000, 3000, 5000, 8000, 12000}) {
      const double latency = cancelAfter(w, Stage::SceneGraph, after_ms);
      QVERIFY2(latency > -2.0, "the scene graph did not start");
      if (latency < 0) continue;  // it ended first: nothing to measure
      latencies_s_.push_back(latency);
      // Nothing partial is kept. A press as the stage was ending may find it complete (a
      // loaded machine takes as long as the last wait): then the whole scene graph stays,
      // which is reset for the next press.
      if (reachedStage(w) == Stage::SceneGraph) {
        QVERIFY(w.pipeline()->resetTo(Stage::Import));
        QTRY_VERIFY_WITH_TIMEOUT(!w.engine()->busy(), kStageTimeoutMs);
      }
      QCOMPARE(reachedStage(w), Stage::Import);
    }
    QVERIFY2(latencies_s_.size() >= 3, "the scene graph ended before most presses");

    // Run the scene graph through; then the RTK and coarse stages, and cancel the fine one.
    QVERIFY(w.pipeline()->runStage(Stage::SceneGraph));
    QTRY_VERIFY_WITH_TIMEOUT(!w.engine()->busy() && reachedStage(w) == Stage::SceneGraph,
                             kStageTimeoutMs);
    QVERIFY(w.pipeline()->runStage(Stage::Coarse));
    QTRY_VERIFY_WITH_TIMEOUT(!w.engine()->busy() && reachedStage(w) == Stage::Coarse,
                             kStageTimeoutMs);
    for (int after_ms : {300, 900}) {
      const double latency = cancelAfter(w, Stage::Fine, after_ms);
      if (latency < 0) continue;
      latencies_s_.push_back(latency);
      // The coarse result is kept (and any fine iteration that had finished).
      QVERIFY(int(reachedStage(w)) >= int(Stage::Coarse));
    }

    QCOMPARE(worker_latencies_s_.size(), latencies_s_.size());
    for (size_t i = 0; i < latencies_s_.size(); ++i)  // the worker returns before the GUI knows
      QVERIFY(worker_latencies_s_[i] <= latencies_s_[i]);
    std::sort(latencies_s_.begin(), latencies_s_.end());
    const double median = latencies_s_[latencies_s_.size() / 2], worst = latencies_s_.back();
    qInfo("Cancel to idle over %zu presses: median %.3f s, max %.3f s", latencies_s_.size(), median,
          worst);
    std::sort(worker_latencies_s_.begin(), worker_latencies_s_.end());
    qInfo("Cancel to the worker's return over %zu presses: median %.3f s, max %.3f s",
          worker_latencies_s_.size(), worker_latencies_s_[worker_latencies_s_.size() / 2],
          worker_latencies_s_.back());
    // The figures (median 0.3 s, max 1 s) are bench-cancel's on an idle machine; here
    // Mesa renders each snapshot (and the test runs alone: RUN_SERIAL), so the bound is
    // looser: still ten times under the minutes Cancel used to wait.
    QVERIFY2(worker_latencies_s_.back() <= 2.0,
             qPrintable(QString::number(worker_latencies_s_.back())));
    QVERIFY2(worst <= 2.0, qPrintable(QString::number(worst)));
    QVERIFY2(median <= 1.0, qPrintable(QString::number(median)));
  }
};

QTEST_MAIN(TestCancel)
#include "test_cancel.moc"
