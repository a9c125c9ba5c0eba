// The engineer's whole workflow through the GUI on the simulated `small` preset: open the
// project, run every stage from the optimisation panel, inspect the scene graph and a loop's
// submaps, reject a loop and watch the metrics change, undo it, toggle before / after, drape
// the overlap raster, edit a parameter, save, recover an autosave, export a LAS that the
// independent reader accepts. Screenshots of every panel go to the test artifacts.
//
// One window walks through the steps in order, one test function per step (Qt Test runs them
// in the order written); each waits for a condition, never for a fixed time.
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QUndoStack>
#include <QUndoView>
#include <QtTest>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "export/las.h"
#include "project/project.h"
#include "support/copc_validator.h"
#include "support/gui_test.h"
#include "support/screenshot.h"
#include "support/small_project.h"
#include "ui/checkpoints_panel.h"
#include "ui/engine_controller.h"
#include "ui/export_dialog.h"
#include "ui/loops_panel.h"
#include "ui/main_window.h"
#include "ui/optimisation_panel.h"
#include "ui/overlap_panel.h"
#include "ui/pipeline_controller.h"
#include "ui/project_document.h"
#include "ui/scene_graph_panel.h"
#include "ui/sessions_panel.h"
#include "widgets/graph_view.h"
#include "widgets/point_cloud_viewport.h"
#include "widgets/series_plot.h"

using namespace umf;
using namespace umf::ui;
using pipeline::Stage;

namespace {
constexpr int kStageTimeoutMs = 240000;

// Distinct saturated colours in an image (coarsely quantised).
int distinctColours(const QImage& image, const QColor& background) {
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 3)
    for (int x = 0; x < image.width(); x += 3) {
      const QColor c = image.pixelColor(x, y);
      if (!test::near(c, background, 40) && c.saturation() > 100)
        colours.insert(c.rgb() & 0xe0e0e0);
    }
  return int(colours.size());
}
}  // namespace

class TestWorkflow : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString project_path_;
  // The walk's window and what one step leaves for the next.
  std::unique_ptr<MainWindow> w_;
  QTimer ticker_;
  int ticks_ = 0;              ///< GUI timer ticks: the GUI thread keeps serving during runs
  double ate_coarse_ = 0.0;    ///< ATE after the coarse stage
  MetricRow full_;             ///< metrics after the fine stage ran to convergence
  graph::Loop chosen_;         ///< the inter-session loop rejected and restored
  size_t history_before_ = 0;  ///< metric rows before the rejection

  bool walk_broken_ = false;  ///< a step failed: the later ones would only repeat it

  MainWindow& w() { return *w_; }

  // The first step (it opens the walk's window) and the tests with windows of their own.
  static bool standsAlone(const char* test) {
    for (const char* name : {"openingShowsTheSessionsAndTheNextStep",
                             "autosaveIsOfferedForRecovery", "removingAndAddingSessionsIsUndoable"})
      if (std::strcmp(test, name) == 0) return true;
    return false;
  }

  // Brings a dock to the front and lets it lay out before anything is grabbed.
  void raiseDock(const char* name) {
    auto* dock = w().findChild<QDockWidget*>(QString::fromLatin1(name));
    QVERIFY2(dock, name);
    dock->raise();
    QTRY_VERIFY(dock->widget()->isVisible());
    QCoreApplication::processEvents();
  }

  static bool reached(const MainWindow& w, Stage stage, const QString& label = {}) {
    const auto snap = w.pipeline()->snapshot();
    return snap && !w.engine()->busy() && snap->reached == stage &&
           (label.isEmpty() || snap->metrics.label.contains(label));
  }

  static QPushButton* button(MainWindow& w, const char* name) {
    auto* b = w.optimisationPanel()->findChild<QPushButton*>(QString::fromLatin1(name));
    if (!b) qFatal("no button %s", name);
    return b;
  }

  // Index of the loop with these keyframe times in the current snapshot, or -1.
  static int findLoop(const RunSnapshot& s, double time_a, double time_b) {
    for (size_t i = 0; i < s.loops.size(); ++i)
      if (std::abs(s.loops[i].time_a - time_a) < 1e-6 &&
          std::abs(s.loops[i].time_b - time_b) < 1e-6)
        return int(i);
    return -1;
  }

  // Our reader gives the expected header and three points; copc must read the same.
  void validateLas(const QString& las_path) {
    auto las = exporter::readLas(las_path.toStdString());
    QVERIFY2(las.has_value(), las ? "" : las.error().describe().c_str());
    const auto& h = las->header;
    nlohmann::json expected = {{"point_count", h.point_count},
                               {"point_format", h.point_format},
                               {"system_identifier", h.system_identifier},
                               {"file_source_id", h.file_source_id},
                               {"wkt_contains", "UTM"},
                               {"min", {h.min.x(), h.min.y(), h.min.z()}},
                               {"max", {h.max.x(), h.max.y(), h.max.z()}},
                               {"points", nlohmann::json::array()}};
    for (size_t i : {size_t(0), las->points.size() / 2, las->points.size() - 1}) {
      const auto& p = las->points[i];
      expected["points"].push_back({{"index", i},
                                    {"x", p.xyz.x()},
                                    {"y", p.xyz.y()},
                                    {"z", p.xyz.z()},
                                    {"source_id", p.source_id},
                                    {"gps_time", p.gps_time}});
    }
    test::validateWithCopc(las_path.toStdString(), expected);
  }

 private Q_SLOTS:
  void initTestCase() {
    test::isolateGuiTest(QStringLiteral("test_workflow"));
    QVERIFY(dir_.isValid());
    // UMF_WORKFLOW_PROJECT runs the same walk on another project (e.g. the demo project).
    if (qEnvironmentVariableIsSet("UMF_WORKFLOW_PROJECT")) {
      project_path_ = qEnvironmentVariable("UMF_WORKFLOW_PROJECT");
      QVERIFY(QFile::exists(project_path_));
      return;
    }
    std::string error;
    project_path_ = test::makeSmallProject(dir_.path(), error);
    QVERIFY2(!project_path_.isEmpty(), error.c_str());
  }

  void cleanupTestCase() { w_.reset(); }

  void init() {
    if (standsAlone(QTest::currentTestFunction())) return;
    if (walk_broken_ || !w_) QSKIP("an earlier step of the walk failed");
  }

  void cleanup() {
    if (QTest::currentTestFailed()) walk_broken_ = true;
  }

  void openingShowsTheSessionsAndTheNextStep() {
    w_ = std::make_unique<MainWindow>();
    w().resize(1700, 1050);
    w().show();
    QVERIFY(QTest::qWaitForWindowExposed(w_.get()));
    connect(&ticker_, &QTimer::timeout, this, [this] { ++ticks_; });
    ticker_.start(50);
    w().openProject(project_path_);
    QTRY_VERIFY_WITH_TIMEOUT(w().workspace() != nullptr && !w().engine()->busy(), kStageTimeoutMs);
    QCOMPARE(w().sessionsPanel()->rowCount(), 4);
    QVERIFY(!w().isWindowModified());
    // The hint names the state and the next action, not "open a project" with one open.
    QVERIFY2(
        w().optimisationPanel()->hintText().contains(QStringLiteral("Next:</b> 1. Scene Graph")),
        qPrintable(w().optimisationPanel()->hintText()));
  }

  void sceneGraphRunsFromThePanel() {
    const int ticks_before = ticks_;
    QTest::mouseClick(button(w(), "runSceneGraph"), Qt::LeftButton);
    QVERIFY(w().engine()->busy());
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::SceneGraph), kStageTimeoutMs);
    QVERIFY2(ticks_ - ticks_before > 20, qPrintable(QString::number(ticks_ - ticks_before)));
    auto* graph = w().sceneGraphPanel()->graphView();
    QCOMPARE(graph->nodeCount(), 4);
    QCOMPARE(graph->componentCount(), 1);
    QVERIFY2(graph->edgeCount() >= 3, qPrintable(QString::number(graph->edgeCount())));
    raiseDock("sceneGraphDock");
    // Click the middle of the first edge: its loops are listed.
    const auto snap = w().pipeline()->snapshot();
    const auto& edge = *std::find_if(snap->graph.edges.begin(), snap->graph.edges.end(),
                                     [](const auto& e) { return e.connected; });
    const QPointF mid = 0.5 * (graph->nodePosition(edge.a) + graph->nodePosition(edge.b));
    QTest::mouseClick(graph, Qt::LeftButton, {}, mid.toPoint());
    auto* edge_loops = w().sceneGraphPanel()->edgeLoops();
    QCOMPARE(edge_loops->rowCount(), edge.loops_accepted + edge.loops_rejected);
    edge_loops->selectRow(0);
    // The chosen loop's scores under the list, its ICP translation σ among them; the grab waits
    // until the label's layout has taken the new text.
    QLabel* scores = nullptr;
    for (auto* label : w().sceneGraphPanel()->findChildren<QLabel*>())
      if (label->text().contains(QStringLiteral("ICP translation σ"))) scores = label;
    QVERIFY(scores != nullptr);
    QTRY_VERIFY(scores->height() >= scores->heightForWidth(scores->width()));
    const QImage graph_png =
        test::grabAndSave(w().sceneGraphPanel(), QStringLiteral("workflow_scene_graph"));
    QVERIFY(distinctColours(graph_png, w().sceneGraphPanel()->palette().base().color()) >= 4);
  }

  void aLoopsSubmapsAreShownPlacedByIcp() {
    QMetaObject::invokeMethod(w_.get(), [this] { w().showLoopSubmaps(0, true); });
    QTRY_VERIFY(w().viewport()->pointCount() > 1000);
    const QImage submaps =
        test::grabAndSave(w().viewport(), QStringLiteral("workflow_loop_submaps_after_icp"));
    QVERIFY(distinctColours(submaps, QColor(25, 28, 34)) >= 2);
  }

  // A manual loop by picking: two clicks on the trajectories choose the keyframes, their
  // submaps are shown before ICP, and confirming adds the loop (undone again right after).
  void aManualLoopIsPickedOnTheTrajectories() {
    const auto snap_sg = w().pipeline()->snapshot();
    w().startManualLoopPick();
    QCOMPARE(w().manualLoopPickStep(), 1);
    w().viewport()->setView(widgets::ViewDirection::Top);
    QCoreApplication::processEvents();
    size_t first_b = 0;  // the first keyframe of another session
    while (first_b < snap_sg->keyframes.size() && snap_sg->keyframes[first_b].session == 0)
      ++first_b;
    QVERIFY(first_b < snap_sg->keyframes.size());
    const QPoint at_a = w().viewport()->project(snap_sg->keyframes[0].position).toPoint();
    const QPoint at_b = w().viewport()->project(snap_sg->keyframes[first_b].position).toPoint();
    // The keyframe under a click (another may be drawn within the 20 px tolerance).
    auto under = [&](const QPoint& at, int k) {
      return k >= 0 &&
             QLineF(w().viewport()->project(snap_sg->keyframes[size_t(k)].position), at).length() <=
                 20.0;
    };
    QTest::mouseClick(w().viewport(), Qt::LeftButton, {}, at_a);
    QCOMPARE(w().manualLoopPickStep(), 2);
    QCOMPARE(w().viewport()->markerCount(), size_t(1));
    const int picked_a = w().pickedKeyframes().first;
    QVERIFY(under(at_a, picked_a));
    const int expected_b = w().keyframeAt(at_b);  // before the click re-fits the camera
    QVERIFY(under(at_b, expected_b) && expected_b != picked_a);
    QTest::mouseClick(w().viewport(), Qt::LeftButton, {}, at_b);
    QCOMPARE(w().manualLoopPickStep(), 3);
    const int picked_b = w().pickedKeyframes().second;
    QCOMPARE(picked_b, expected_b);
    // The pair's submaps, before ICP, in two session colours.
    QVERIFY(w().viewport()->pointCount() > 1000);
    QCOMPARE(w().viewport()->cloud().session_id.front(), uint16_t(1));
    QCOMPARE(w().viewport()->cloud().session_id.back(), uint16_t(2));
    test::grabAndSave(w().viewport(), QStringLiteral("workflow_manual_loop_picked"));
    const int undo_count = w().document()->undoStack()->count();
    QVERIFY(w().confirmPickedLoop());
    QCOMPARE(w().manualLoopPickStep(), 0);
    QCOMPARE(w().document()->undoStack()->count(), undo_count + 1);
    const auto& added = w().document()->project().loop_decisions.back();
    QCOMPARE(added.verdict, project::LoopVerdict::AddManual);
    const auto& kf_a = snap_sg->keyframes[size_t(picked_a)];
    const auto& kf_b = snap_sg->keyframes[size_t(picked_b)];
    QCOMPARE(added.session_a, snap_sg->session_ids[size_t(kf_a.session)]);
    QCOMPARE(added.session_b, snap_sg->session_ids[size_t(kf_b.session)]);
    QCOMPARE(added.time_a, kf_a.t_s);
    QCOMPARE(added.time_b, kf_b.t_s);
    QTRY_VERIFY_WITH_TIMEOUT(!w().engine()->busy(), kStageTimeoutMs);
    w().document()->undoStack()->undo();
    QVERIFY(w().document()->project().loop_decisions.empty());
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::SceneGraph), kStageTimeoutMs);
    w().viewport()->setView(widgets::ViewDirection::Iso);
  }

  // 2. RTK, 3. coarse: the coarse graph halves the RTK-only error at least.
  void rtkThenCoarseReduceTheError() {
    QVERIFY(w().optimisationPanel()->hintText().contains(QStringLiteral("2. RTK Alignment")));
    QTest::mouseClick(button(w(), "runRtk"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::Rtk), kStageTimeoutMs);
    QVERIFY(w().optimisationPanel()->hintText().contains(QStringLiteral("3. Coarse")));
    const double ate_rtk = w().pipeline()->snapshot()->metrics.ate_m;
    QTest::mouseClick(button(w(), "runCoarse"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::Coarse), kStageTimeoutMs);
    ate_coarse_ = w().pipeline()->snapshot()->metrics.ate_m;
    const bool small = !qEnvironmentVariableIsSet("UMF_WORKFLOW_PROJECT");
    QVERIFY2(ate_coarse_ < 0.5 * ate_rtk && (!small || ate_coarse_ < 0.15),
             qPrintable(QStringLiteral("ATE rtk %1 coarse %2").arg(ate_rtk).arg(ate_coarse_)));
  }

  // 4. One fine step, then to convergence: every iteration is a row of its own.
  void fineStepThenToConvergence() {
    QTest::mouseClick(button(w(), "stepFine"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::Fine, QStringLiteral("fine 1")), kStageTimeoutMs);
    QCOMPARE(w().pipeline()->snapshot()->scenes.front().fine.size(), size_t(1));
    QTest::mouseClick(button(w(), "runFine"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::Fine) && w().pipeline()->snapshot()->fine_done,
                             kStageTimeoutMs);
    full_ = w().pipeline()->snapshot()->metrics;
    QVERIFY(std::abs(full_.ate_m - ate_coarse_) < 0.01);  // fine keeps the coarse ATE within 1 cm
    QVERIFY(full_.thickness_m > 0.0);
    QCOMPARE(w().optimisationPanel()->metricsTable()->rowCount(),
             int(w().pipeline()->history().size()));
    const size_t iterations = w().pipeline()->snapshot()->scenes.front().fine.size();
    QVERIFY(iterations >= 2);
    QStringList labels;
    for (const auto& row : w().pipeline()->history()) labels << row.label;
    for (size_t k = 1; k <= iterations; ++k)
      QVERIFY2(labels.contains(QStringLiteral("fine %1").arg(k)), qPrintable(labels.join(", ")));
    QCOMPARE(labels.back(), QStringLiteral("fine %1").arg(iterations));
    QVERIFY(w().optimisationPanel()->hintText().contains(QStringLiteral("Export Accuracy Report")));
    QVERIFY(w().optimisationPanel()->curve()->seriesCount() >= 2);
    raiseDock("optimisationDock");
    test::grabAndSave(w().optimisationPanel(), QStringLiteral("workflow_optimisation_panel"));
    const QImage map = test::grabAndSave(w().viewport(), QStringLiteral("workflow_viewport_fine"));
    QVERIFY(distinctColours(map, QColor(25, 28, 34)) >= 4);
    QVERIFY(w().viewport()->overlayLineCount() >= 4);  // trajectories and loop edges
  }

  // Colour by the RTK prediction's σ: a scalar per point, larger in dropouts.
  void theMapIsColouredByRtkSigma() {
    auto* colour = w().findChild<QComboBox*>(QStringLiteral("colorMode"));
    colour->setCurrentIndex(4);
    QCOMPARE(w().viewport()->colorMode(), widgets::ColorMode::Scalar);
    const auto range = w().viewport()->colorRange();
    QVERIFY2(range.first > 0.0 && range.second < 5.0 && range.second > range.first,
             qPrintable(QStringLiteral("%1 .. %2").arg(range.first).arg(range.second)));
    test::grabAndSave(w().viewport(), QStringLiteral("workflow_viewport_rtk_sigma"));
    colour->setCurrentIndex(3);  // session
  }

  // A session's own colour, chosen by the user (undoable like every decision).
  void aSessionColourIsAnUndoableDecision() {
    w().document()->setSessionColor(1, 0xffffff);
    QCOMPARE(w().viewport()->sessionColorOf(1), QColor(255, 255, 255));
    w().document()->undoStack()->undo();
    QCOMPARE(w().viewport()->sessionColorOf(1), widgets::sessionColor(1));
  }

  // Overlap QA: every overlapping pair, a drawn raster, the draped difference.
  void overlapQaShowsThePairsBroughtTogether() {
    raiseDock("overlapDock");
    auto* pairs = w().overlapPanel()->pairsTable();
    QVERIFY(pairs->rowCount() >= 3);
    QVERIFY(!w().overlapPanel()->rasterView()->pixmap().isNull());
    test::grabAndSave(w().overlapPanel(), QStringLiteral("workflow_overlap_qa"));
    QVERIFY(test::countNonBackground(w().overlapPanel()->rasterView()->grab().toImage(),
                                     w().overlapPanel()->palette().window().color()) > 1000);
    QString csv_error;
    const QString csv = dir_.filePath(QStringLiteral("overlap.csv"));
    QVERIFY2(w().overlapPanel()->exportCsv(csv, &csv_error), qPrintable(csv_error));
    QFile csv_file(csv);
    QVERIFY(csv_file.open(QIODevice::ReadOnly));
    QCOMPARE(csv_file.readAll().count('\n'), pairs->rowCount() + 1);
    // Against the RTK-only georeference, the optimisation has brought the surfaces together.
    const auto& qa_now = w().pipeline()->snapshot()->overlap;
    const auto& qa_rtk = w().pipeline()->snapshot()->overlap_unoptimised;
    QCOMPARE(qa_rtk.size(), qa_now.size());
    double worst_now = 0.0, worst_rtk = 0.0;
    for (size_t k = 0; k < qa_now.size(); ++k)
      worst_now = std::max(worst_now, qa_now[k].dz_abs_p95_m),
      worst_rtk = std::max(worst_rtk, qa_rtk[k].dz_abs_p95_m);
    QVERIFY2(worst_now < 0.5 * worst_rtk,
             qPrintable(QStringLiteral("%1 vs %2").arg(worst_now).arg(worst_rtk)));
    w().overlapPanel()->showWhen(OverlapPanel::When::BeforeOptimisation);
    test::grabAndSave(w().overlapPanel(),
                      QStringLiteral("workflow_overlap_qa_before_optimisation"));
    w().overlapPanel()->showWhen(OverlapPanel::When::AfterLastStep);
    w().drapeOverlap(w().pipeline()->snapshot()->overlap.front());
    QCOMPARE(w().viewport()->colorMode(), widgets::ColorMode::Scalar);
    test::grabAndSave(w().viewport(), QStringLiteral("workflow_viewport_overlap_draped"));
  }

  // Reject an accepted inter-session loop: the run is recomputed and the metrics change.
  void rejectingALoopChangesTheMetrics() {
    raiseDock("loopsDock");
    auto* loops = w().loopsPanel();
    loops->setFilter(1, QString());  // accepted only
    const auto before = w().pipeline()->snapshot();
    int row = -1;
    for (int r = 0; r < loops->visibleRows(); ++r)
      if (before->loops[size_t(loops->loopAtRow(r))].kind == graph::LoopKind::Inter) {
        row = r;
        break;
      }
    QVERIFY(row >= 0);
    chosen_ = before->loops[size_t(loops->loopAtRow(row))];
    loops->table()->selectRow(row);
    history_before_ = w().pipeline()->history().size();
    QTest::mouseClick(loops->findChild<QPushButton*>(QStringLiteral("rejectLoop")), Qt::LeftButton);
    QVERIFY(w().isWindowModified());
    QCOMPARE(w().document()->project().loop_decisions.size(), size_t(1));
    QTRY_VERIFY_WITH_TIMEOUT(w().pipeline()->history().size() > history_before_ &&
                                 reached(w(), Stage::Fine) && w().pipeline()->snapshot()->fine_done,
                             kStageTimeoutMs);
    const auto after = w().pipeline()->snapshot();
    const int index = findLoop(*after, chosen_.time_a, chosen_.time_b);
    QVERIFY(index >= 0);
    QVERIFY(!after->loops[size_t(index)].accepted);
    QCOMPARE(QString::fromStdString(after->loops[size_t(index)].reason),
             QStringLiteral("rejected by the user"));
    // One fewer at least: a pair left with fewer than min_pair_loops loses the other one too.
    QVERIFY(after->metrics.loops_accepted < full_.loops_accepted);
    QVERIFY2(after->metrics.cost != full_.cost || after->metrics.thickness_m != full_.thickness_m,
             "the metrics did not respond to the rejected loop");
    loops->setFilter(0, QString());
    test::grabAndSave(loops, QStringLiteral("workflow_loop_review_after_reject"));
    test::grabAndSave(w().undoView(), QStringLiteral("workflow_history"));
    QCOMPARE(w().undoView()->stack()->count(), 1);
  }

  void beforeAndAfterToggle() {
    const auto now = w().pipeline()->snapshot();
    QVERIFY(!now->cloud_before.empty());
    w().showBefore(true);
    QCOMPARE(w().viewport()->pointCount(), now->cloud_before.size());
    w().showBefore(false);
    QCOMPARE(w().viewport()->pointCount(), now->cloud.size());
  }

  // Undo: the loop is accepted again and the metrics come back.
  void undoingTheRejectionBringsTheMetricsBack() {
    w().document()->undoStack()->undo();
    QVERIFY(!w().isWindowModified());
    QTRY_VERIFY_WITH_TIMEOUT(w().pipeline()->history().size() > history_before_ + 1 &&
                                 reached(w(), Stage::Fine) && w().pipeline()->snapshot()->fine_done,
                             kStageTimeoutMs);
    const auto after = w().pipeline()->snapshot();
    const int index = findLoop(*after, chosen_.time_a, chosen_.time_b);
    QVERIFY(index >= 0 && after->loops[size_t(index)].accepted);
    QCOMPARE(after->metrics.loops_accepted, full_.loops_accepted);
    QVERIFY2(std::abs(after->metrics.ate_m - full_.ate_m) < 0.005,
             qPrintable(QStringLiteral("%1 vs %2").arg(after->metrics.ate_m).arg(full_.ate_m)));
  }

  // A parameter edit is a decision too: undoable, and it redoes its stage onwards.
  void aParameterEditRedoesItsStageAndUndoes() {
    w().document()->setParameter(QStringLiteral("fine"), QStringLiteral("max_iterations"), 1,
                                 false);
    QVERIFY(w().isWindowModified());
    auto* editor = qobject_cast<QSpinBox*>(w().optimisationPanel()->parameterEditor(
        QStringLiteral("fine"), QStringLiteral("max_iterations")));
    QVERIFY(editor);
    QCOMPARE(editor->value(), 1);
    QTRY_VERIFY_WITH_TIMEOUT(reached(w(), Stage::Fine) && w().pipeline()->snapshot()->fine_done &&
                                 w().pipeline()->snapshot()->scenes.front().fine.size() == 1,
                             kStageTimeoutMs);
    w().document()->undoStack()->undo();
    QCOMPARE(editor->value(), 5);
    QTRY_VERIFY_WITH_TIMEOUT(!w().engine()->busy(), kStageTimeoutMs);
  }

  // Save with a decision in it; the file holds it.
  void savingKeepsTheDecisions() {
    auto* loops = w().loopsPanel();
    loops->setFilter(1, QString());
    loops->table()->selectRow(0);
    loops->rejectSelected();
    const QString saved = dir_.filePath(QStringLiteral("saved.umf.json"));
    QVERIFY(w().saveProjectAs(saved));
    QVERIFY(!w().isWindowModified());
    auto reloaded = project::loadProject(saved.toStdString());
    QVERIFY(reloaded.has_value());
    QCOMPARE(reloaded->loop_decisions.size(), size_t(1));
    QCOMPARE(reloaded->loop_decisions[0].verdict, project::LoopVerdict::Reject);
    QTRY_VERIFY_WITH_TIMEOUT(!w().engine()->busy() && w().pipeline()->snapshot()->fine_done,
                             kStageTimeoutMs);
  }

  // Export: LAS that the independent reader accepts, PLY, trajectories.
  void exportWritesWhatTheIndependentReaderAccepts() {
    ExportDialog* dialog = w().showExportDialog();
    const QString out = dir_.filePath(QStringLiteral("export"));
    dialog->setFolder(out);
    QVERIFY(dialog->startExport());
    QTRY_VERIFY_WITH_TIMEOUT(dialog->resultText().contains(QStringLiteral("Wrote")),
                             kStageTimeoutMs);
    test::grabAndSave(dialog, QStringLiteral("workflow_export_dialog"));
    QVERIFY(QFile::exists(out + QStringLiteral("/map.las")));
    QVERIFY(QFile::exists(out + QStringLiteral("/map.ply")));
    QVERIFY(QFile::exists(out + QStringLiteral("/trajectory_") +
                          w().pipeline()->snapshot()->session_names[0] + QStringLiteral(".txt")));
    validateLas(out + QStringLiteral("/map.las"));
    test::grabAndSave(w_.get(), QStringLiteral("workflow_main_window"));
  }

  // Checkpoints: imported as an undoable decision, the current map checked at once, the
  // dock and the viewport markers show them.
  void checkpointsCheckTheCurrentMap() {
    QString checkpoint_csv =
        QFileInfo(project_path_).dir().filePath(QStringLiteral("survey/checkpoints.csv"));
    if (!QFile::exists(checkpoint_csv))
      checkpoint_csv = QFileInfo(project_path_).dir().filePath(QStringLiteral("checkpoints.csv"));
    QVERIFY2(QFile::exists(checkpoint_csv), qPrintable(checkpoint_csv));
    const int undo_before_checkpoints = w().document()->undoStack()->count();
    const bool had_checkpoints = !w().document()->project().checkpoints_path.empty();  // the demo
    w().importCheckpoints(checkpoint_csv);
    QCOMPARE(w().document()->undoStack()->count(),
             undo_before_checkpoints + (had_checkpoints ? 0 : 1));
    QTRY_VERIFY_WITH_TIMEOUT(
        w().pipeline()->snapshot()->checkpoints.has_value() && !w().engine()->busy(),
        kStageTimeoutMs);
    const auto& checked = *w().pipeline()->snapshot()->checkpoints;
    QVERIFY2(checked.figures.count_v >= 30, qPrintable(QString::number(checked.figures.count_v)));
    QVERIFY2(checked.figures.rmse_v_m > 0.0 && checked.figures.rmse_v_m < 0.06,
             qPrintable(QString::number(checked.figures.rmse_v_m)));
    QCOMPARE(w().checkpointsPanel()->table()->rowCount(), int(checked.residuals.size()));
    QCOMPARE(w().viewport()->markerCount(), checked.residuals.size());
    QCOMPARE(w().pipeline()->history().back().checkpoint_rmse_v_m, checked.figures.rmse_v_m);
    raiseDock("checkpointsDock");
    test::grabAndSave(w().checkpointsPanel(), QStringLiteral("workflow_checkpoints"));
    test::grabAndSave(w().viewport(), QStringLiteral("workflow_viewport_checkpoints"));
  }

  // The accuracy class chosen in the Checkpoints dock is a project decision the report tests;
  // File → Export Accuracy Report uses the same engine as the CLI's `report`, PDF and HTML.
  void theAccuracyReportCarriesTheCheckpointsAndFigures() {
    QVERIFY(w().pipeline()->snapshot()->checkpoints.has_value());
    const auto& checked = *w().pipeline()->snapshot()->checkpoints;
    auto* class_v = w().findChild<QDoubleSpinBox*>(QStringLiteral("accuracyClassV"));
    QVERIFY(class_v);
    class_v->setValue(5.0);
    Q_EMIT class_v->editingFinished();
    QCOMPARE(w().document()->project().export_settings.class_rmse_v_m, 0.05);
    const QString report_pdf = dir_.filePath(QStringLiteral("accuracy-report.pdf"));
    const QString report_html = dir_.filePath(QStringLiteral("accuracy-report.html"));
    QVERIFY(w().exportReport(report_pdf));
    QVERIFY(w().exportReport(report_html));
    QVERIFY(QFileInfo(report_pdf).size() > 5000);
    QFile html_file(report_html);
    QVERIFY(html_file.open(QIODevice::ReadOnly));
    const QString html = QString::fromUtf8(html_file.readAll());
    QVERIFY(html.contains(QStringLiteral("Positional accuracy report")));
    QVERIFY(html.contains(w().pipeline()->snapshot()->session_names[0]));
    const QString rmse_v_cm = QString::number(100.0 * checked.figures.rmse_v_m, 'f', 1);
    QVERIFY2(html.contains(QStringLiteral("vertical (RMSE<sub>V</sub>)")), "no checkpoint table");
    QVERIFY2(html.contains(QStringLiteral("<td>%1</td>").arg(rmse_v_cm)), qPrintable(rmse_v_cm));
    QVERIFY(html.contains(checked.figures.rmse_v_m <= 0.05
                              ? QStringLiteral("<td>meets 5.0 cm</td>")
                              : QStringLiteral("does not meet</b> 5.0 cm")));
    // Its figures: the MOGP-RTK chart of every session, the scene graph, the overlap rasters.
    const auto& names = w().pipeline()->snapshot()->session_names;
    for (const auto& name : names)
      QVERIFY2(html.contains(name + QStringLiteral(": MOGP-RTK uncertainty")), qPrintable(name));
    QVERIFY(html.contains(QStringLiteral("Figure: the scene graph")));
    QCOMPARE(int(html.count(QStringLiteral("Figure: height difference"))),
             int(w().pipeline()->snapshot()->overlap.size()));
  }

  // Re-verify the chosen loop by ICP: a fresh measurement, the same verdict on the same data.
  void reverifyingALoopGivesTheSameVerdict() {
    const auto snap_before = w().pipeline()->snapshot();
    const int i = findLoop(*snap_before, chosen_.time_a, chosen_.time_b);
    QVERIFY(i >= 0);
    const size_t history_reverify = w().pipeline()->history().size();
    QVERIFY(w().pipeline()->reverifyLoops({size_t(i)}));
    QTRY_VERIFY_WITH_TIMEOUT(
        w().pipeline()->history().size() > history_reverify && !w().engine()->busy(),
        kStageTimeoutMs);
    const auto& again = w().pipeline()->snapshot()->loops[size_t(i)];
    QCOMPARE(again.verified, snap_before->loops[size_t(i)].verified);
    QVERIFY(std::abs(again.icp_rmse_m - snap_before->loops[size_t(i)].icp_rmse_m) < 1e-3);
    QCOMPARE(again.votes, snap_before->loops[size_t(i)].votes);
  }

  // A manual loop between the keyframes of the loop chosen above: verified by ICP from the
  // current relative pose, kept against RANSAC.
  void aManualLoopFromTheLoopsPanelIsKept() {
    const auto& kfs = w().pipeline()->snapshot()->keyframes;
    size_t kf_a = kfs.size(), kf_b = kfs.size();
    for (size_t k = 0; k < kfs.size(); ++k) {
      if (kfs[k].session == chosen_.session_a && std::abs(kfs[k].t_s - chosen_.time_a) < 1e-6)
        kf_a = k;
      if (kfs[k].session == chosen_.session_b && std::abs(kfs[k].t_s - chosen_.time_b) < 1e-6)
        kf_b = k;
    }
    QVERIFY(kf_a < kfs.size() && kf_b < kfs.size());
    const size_t history_manual = w().pipeline()->history().size();
    w().loopsPanel()->addManualLoop(kf_a, kf_b);
    QTRY_VERIFY_WITH_TIMEOUT(w().pipeline()->history().size() > history_manual &&
                                 reached(w(), Stage::Fine) && w().pipeline()->snapshot()->fine_done,
                             kStageTimeoutMs);
    const auto& with_manual = w().pipeline()->snapshot()->loops;
    QVERIFY(std::any_of(with_manual.begin(), with_manual.end(),
                        [](const graph::Loop& l) { return l.manual && l.accepted; }));
    QVERIFY(ticks_ > 100);
    w_.reset();  // the walk ends here; the tests below open windows of their own
  }

  void autosaveIsOfferedForRecovery() {
    const QString path = dir_.filePath(QStringLiteral("recover.umf.json"));
    QFile::remove(path);
    QVERIFY(QFile::copy(project_path_, path));
    {
      MainWindow w;
      w.openProject(path);
      QTRY_VERIFY_WITH_TIMEOUT(w.workspace() != nullptr && !w.engine()->busy(), kStageTimeoutMs);
      w.document()->setSessionFixed(2, true);
      QVERIFY(w.isWindowModified());
      QString error;
      QVERIFY2(w.document()->autosaveNow(&error), qPrintable(error));
      QVERIFY(project::hasRecovery(path.toStdString()));
    }  // "crash": the window goes without saving
    MainWindow again;
    again.openProject(path);
    QTRY_VERIFY_WITH_TIMEOUT(again.workspace() != nullptr && !again.engine()->busy(),
                             kStageTimeoutMs);
    QVERIFY(again.isWindowModified());
    QVERIFY(again.document()->project().session(2)->fixed);
    QVERIFY(again.logText().contains(QStringLiteral("recovered")));
  }

  void removingAndAddingSessionsIsUndoable() {
    MainWindow w;
    w.openProject(project_path_);
    QTRY_VERIFY_WITH_TIMEOUT(w.workspace() != nullptr && !w.engine()->busy(), kStageTimeoutMs);
    const QString folder = QString::fromStdString(w.workspace()->sessions.back().folder);
    w.document()->removeSession(w.workspace()->sessions.back().info.id);
    QTRY_VERIFY_WITH_TIMEOUT(w.workspace()->sessions.size() == 3 && !w.engine()->busy(),
                             kStageTimeoutMs);
    QCOMPARE(w.sessionsPanel()->rowCount(), 3);
    w.document()->undoStack()->undo();
    QTRY_VERIFY_WITH_TIMEOUT(w.workspace()->sessions.size() == 4 && !w.engine()->busy(),
                             kStageTimeoutMs);
    // Adding a folder that is already in the project changes nothing.
    const int before = w.document()->undoStack()->count();
    w.addSessionFolders({folder});
    QCOMPARE(w.document()->undoStack()->count(), before);
    // A folder that is not a session is reported, and the app keeps running.
    w.addSessionFolders({dir_.filePath(QStringLiteral("not-a-session"))});
    QTRY_VERIFY_WITH_TIMEOUT(
        !w.engine()->busy() && w.logText().contains(QStringLiteral("not-a-session")),
        kStageTimeoutMs);
    QCOMPARE(w.workspace()->sessions.size(), size_t(4));
  }
};

UMF_GUI_TEST_MAIN(TestWorkflow)
#include "test_workflow.moc"
