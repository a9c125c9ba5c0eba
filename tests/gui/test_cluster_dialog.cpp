// Pipeline → Run on Cluster… on the simulated `small` project: an unsaved project is refused,
// the Slurm scripts are written (job arrays over the sessions and the map parts, chained by
// afterok), and "Run Here" runs the same steps until the status table shows every step done
// and the map, poses and report are in the output folder.
#include <QFile>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>

#include "support/gui_test.h"
#include "support/screenshot.h"
#include "support/small_project.h"
#include "ui/cluster_dialog.h"
#include "ui/engine_controller.h"
#include "ui/main_window.h"
#include "ui/pipeline_controller.h"

using namespace umf;
using namespace umf::ui;

namespace {
QString fileText(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}
}  // namespace

class TestClusterDialog : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString project_;

 private Q_SLOTS:
  void initTestCase() {
    test::isolateGuiTest(QStringLiteral("test_cluster_dialog"));
    qputenv("UMF_CLI", UMF_CLI_PATH);
    std::string error;
    project_ = test::makeSmallProject(dir_.path(), error);
    QVERIFY2(!project_.isEmpty(), error.c_str());
  }

  void anUnsavedProjectIsRefused() {
    MainWindow w;
    ClusterDialog* dialog = w.showClusterDialog();
    dialog->setOutputFolder(dir_.filePath(QStringLiteral("never")));
    QVERIFY(!dialog->writeScripts());
    QVERIFY(!dialog->runHere());
    QVERIFY(!QFile::exists(dir_.filePath(QStringLiteral("never/workflow"))));
  }

  void scriptsAreWrittenAndTheStepsRunHere() {
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    w.openProject(project_);
    QTRY_VERIFY_WITH_TIMEOUT(w.workspace() != nullptr && !w.engine()->busy(), 240000);
    ClusterDialog* dialog = w.showClusterDialog();
    const QString out = dir_.filePath(QStringLiteral("batch"));
    dialog->setOutputFolder(out);
    dialog->setParts(2);
    QVERIFY(dialog->writeScripts());
    QTRY_VERIFY_WITH_TIMEOUT(!dialog->busy(), 120000);
    const QString prepare = fileText(out + QStringLiteral("/workflow/prepare.sbatch"));
    QVERIFY2(prepare.contains(QStringLiteral("#SBATCH --array=1,2,3,4\n")), qPrintable(prepare));
    QVERIFY(fileText(out + QStringLiteral("/workflow/export.sbatch"))
                .contains(QStringLiteral("#SBATCH --array=1,2\n")));
    const QString submit = fileText(out + QStringLiteral("/workflow/submit.sh"));
    QVERIFY2(submit.contains(QStringLiteral("--dependency=afterok")), qPrintable(submit));
    QVERIFY(fileText(out + QStringLiteral("/workflow/verify-loops.sbatch"))
                .contains(QStringLiteral("#SBATCH --array=1,2\n")));
    // The status before anything ran: ten steps (4 prepare, 2 loop slices, solve, 2 parts,
    // merge), all missing.
    dialog->refreshStatus();
    QTRY_VERIFY_WITH_TIMEOUT(dialog->stepsTable()->rowCount() == 4 + 2 + 1 + 2 + 1, 60000);
    for (int r = 0; r < dialog->stepsTable()->rowCount(); ++r)
      QCOMPARE(dialog->stepsTable()->item(r, 2)->text(), QStringLiteral("missing"));
    QVERIFY(!dialog->complete());

    QSignalSpy completed(dialog, &ClusterDialog::completed);
    QVERIFY(dialog->runHere());
    QTRY_VERIFY_WITH_TIMEOUT(!dialog->busy(), 600000);
    QTRY_VERIFY_WITH_TIMEOUT(dialog->complete(), 60000);
    QVERIFY2(dialog->logText().contains(QStringLiteral("10 steps run, 0 found in the cache")),
             qPrintable(dialog->logText()));
    QCOMPARE(completed.count(), 1);
    for (int r = 0; r < dialog->stepsTable()->rowCount(); ++r)
      QCOMPARE(dialog->stepsTable()->item(r, 2)->text(), QStringLiteral("done"));
    QVERIFY(QFileInfo(out + QStringLiteral("/map.las")).size() > 100000);
    QVERIFY(QFile::exists(out + QStringLiteral("/report.json")));
    QVERIFY(QFile::exists(out + QStringLiteral("/poses/flight-01.txt")));
    QVERIFY(w.logText().contains(QStringLiteral("batch workflow is complete")));
    test::grabAndSave(dialog, QStringLiteral("cluster_dialog_complete"));

    // Loaded into the project: the window's own run takes the workflow's scene graph from the
    // cache (no keyframe pass) and ends at the fine stage with the workflow's loops.
    auto* load = dialog->findChild<QPushButton*>(QStringLiteral("clusterLoad"));
    QVERIFY(load && load->isEnabled());
    load->click();
    QTRY_VERIFY_WITH_TIMEOUT(!w.engine()->busy(), 600000);
    const auto snapshot = w.pipeline()->snapshot();
    QVERIFY(snapshot && snapshot->reached == pipeline::Stage::Fine);
    auto timed = [&](const char* name) {
      return std::any_of(snapshot->stage_timings.begin(), snapshot->stage_timings.end(),
                         [&](const StageTiming& t) { return t.name == name; });
    };
    QVERIFY(timed("scene_graph/from_workflow_cache"));
    QVERIFY(!timed("scene_graph/keyframe_pass"));
    QVERIFY(w.logText().contains(QStringLiteral("loading the batch workflow's result")));
  }
};

UMF_GUI_TEST_MAIN(TestClusterDialog)
#include "test_cluster_dialog.moc"
