#include <QElapsedTimer>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>
#include <atomic>
#include <set>
#include <thread>

#include "pipeline/workspace.h"
#include "support/gui_test.h"
#include "support/screenshot.h"
#include "ui/about_dialog.h"
#include "ui/engine_controller.h"
#include "ui/main_window.h"
#include "ui/rtk_panel.h"
#include "ui/sessions_panel.h"
#include "widgets/point_cloud_viewport.h"
#include "widgets/series_plot.h"

using namespace umf;
using namespace umf::ui;

class TestMainWindow : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void initTestCase() { test::isolateGuiTest(QStringLiteral("test_main_window")); }

  void aboutListsEveryLibraryVersion() {
    const QString text = AboutDialog::versionLines().join('\n');
    for (const char* library :
         {"Qt 6.", "VTK 9.", "PCL 1.13", "Ceres 2.1", "GeographicLib 2.", "OpenCV 4.", "Eigen 3.4"})
      QVERIFY2(text.contains(QLatin1String(library)), library);
  }

  void eventLoopKeepsServingWhileAJobRuns() {
    EngineController engine;
    QSignalSpy finished(&engine, &EngineController::finished);
    QSignalSpy progress(&engine, &EngineController::progress);
    int ticks = 0;
    QTimer timer;
    connect(&timer, &QTimer::timeout, [&] { ++ticks; });
    timer.start(10);
    const bool started = engine.start(QStringLiteral("busy"), [](ProgressSink& sink) {
      for (int i = 0; i < 40; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        sink.report(i / 40.0, "working");
      }
      return QString();
    });
    QVERIFY(started);
    QVERIFY(engine.busy());
    QVERIFY(!engine.start(QStringLiteral("second"), [](ProgressSink&) { return QString(); }));
    QVERIFY(finished.wait(5000));
    QVERIFY2(ticks >= 10, qPrintable(QStringLiteral("GUI thread ticked %1 times").arg(ticks)));
    QVERIFY(progress.count() > 5);
    QCOMPARE(finished.first().at(1).toString(), QString());
    QCOMPARE(finished.first().at(2).toBool(), false);
    QVERIFY(!engine.busy());
  }

  void cancelStopsTheJobAndErrorsAreReported() {
    EngineController engine;
    QSignalSpy finished(&engine, &EngineController::finished);
    std::atomic<bool> saw_cancel{false};
    engine.start(QStringLiteral("long"), [&](ProgressSink& sink) {
      while (!sink.cancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      saw_cancel = true;
      return QString();
    });
    QTimer::singleShot(50, &engine, &EngineController::cancel);
    QVERIFY(finished.wait(5000));
    QVERIFY(saw_cancel);
    QCOMPARE(finished.first().at(2).toBool(), true);
    engine.start(QStringLiteral("failing"),
                 [](ProgressSink&) -> QString { throw std::runtime_error("boom"); });
    QVERIFY(finished.wait(5000));
    QVERIFY(finished.last().at(1).toString().contains(QStringLiteral("boom")));
  }

  void demoProjectOpensWithSessionsAndRtkPlots() {
    MainWindow window;
    window.resize(1500, 950);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // The GUI thread keeps serving while the demo is simulated and opened on the worker: the
    // longest pause between two ticks of a 50 ms timer stays under a second (measured 64 ms
    // idle, 520 ms with two busy loops beside it on 2 cores). A pause, not a tick count: the
    // count drops with every other test running beside this one, a blocked thread is one pause.
    QElapsedTimer elapsed;
    qint64 last_tick = 0, longest_pause = 0;
    QTimer timer;
    connect(&timer, &QTimer::timeout, [&] {
      longest_pause = std::max(longest_pause, elapsed.elapsed() - last_tick);
      last_tick = elapsed.elapsed();
    });
    elapsed.start();
    timer.start(50);
    window.loadDemo();
    QTRY_VERIFY_WITH_TIMEOUT(window.workspace() != nullptr, 240000);
    QVERIFY2(longest_pause < 1000, qPrintable(QString("the GUI thread paused %1 ms in %2 ms")
                                                  .arg(longest_pause)
                                                  .arg(elapsed.elapsed())));
    const auto ws = window.workspace();
    QCOMPARE(ws->sessions.size(), size_t(4));
    QVERIFY(ws->errors.empty());
    for (const auto& r : ws->own_rtk.sessions) QVERIFY2(r.ok, r.message.c_str());
    QCOMPARE(window.sessionsPanel()->rowCount(), 4);
    QVERIFY(window.viewport()->pointCount() > 100'000);
    QCOMPARE(window.viewport()->colorMode(), widgets::ColorMode::Session);
    // The DTW plot holds raw, aligned and odometry series; the GP plot band, mean, samples.
    QCOMPARE(window.rtkPanel()->alignmentPlot()->seriesCount(), 3);
    QVERIFY(window.rtkPanel()->gpPlot()->seriesCount() >= 4);
    QTest::qWait(300);
    test::grabAndSave(&window, QStringLiteral("main_window_demo_project"));
    const QImage view =
        test::grabAndSave(window.viewport(), QStringLiteral("main_window_viewport_sessions"));
    QVERIFY(test::countNonBackground(view, QColor(25, 28, 34)) > view.width() * view.height() / 10);
    // Session colours: at least three distinct palette colours are on screen.
    std::set<QRgb> colours;
    for (int y = 0; y < view.height(); y += 4)
      for (int x = 0; x < view.width(); x += 4) {
        const QColor c = view.pixelColor(x, y);
        if (!test::near(c, QColor(25, 28, 34), 40) && c.saturation() > 120)
          colours.insert(c.rgb() & 0xe0e0e0);
      }
    QVERIFY2(colours.size() >= 3, qPrintable(QString::number(colours.size())));
    test::grabAndSave(window.rtkPanel(), QStringLiteral("rtk_panel"));
    QVERIFY(window.windowTitle().contains(QStringLiteral("demo")));
    QCOMPARE(window.recentProjects().first(), QString::fromStdString(ws->project_path));
  }

  void badProjectIsReportedAndTheAppKeepsRunning() {
    MainWindow window;
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("broken.umf.json"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{ not json");
    f.close();
    QSignalSpy finished(window.engine(), &EngineController::finished);
    window.openProject(path);
    QVERIFY(finished.wait(10000));
    QVERIFY(window.logText().contains(QStringLiteral("broken.umf.json: invalid JSON")));
    QVERIFY(window.workspace() == nullptr);
  }

  void recentProjectsAreKeptNewestFirstAndBounded() {
    MainWindow window;
    for (int i = 0; i < 12; ++i)
      window.addRecentProject(QStringLiteral("/tmp/p%1.umf.json").arg(i));
    window.addRecentProject(QStringLiteral("/tmp/p5.umf.json"));
    const QStringList recent = window.recentProjects();
    QCOMPARE(recent.size(), 8);
    QCOMPARE(recent.first(), QStringLiteral("/tmp/p5.umf.json"));
    QCOMPARE(recent.count(QStringLiteral("/tmp/p5.umf.json")), 1);
  }

  void viewSettingsPersistAcrossSessions() {
    {
      MainWindow window;
      window.show();
      window.viewport()->setPointSize(5);
      window.close();
    }
    MainWindow again;
    QCOMPARE(again.viewport()->pointSize(), 5.f);
  }
};

UMF_GUI_TEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
