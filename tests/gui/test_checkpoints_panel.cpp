// The Checkpoints dock: per checkpoint the map's dz after the last step and before it, the
// horizontal offset of resolved roof corners, the dz cell coloured blue (map below) to red
// (map above); above the table the ASPRS Edition 2 figures of both states and the warnings.
#include <QDoubleSpinBox>
#include <QLabel>
#include <QSignalSpy>
#include <QTableWidget>
#include <QtTest>
#include <cmath>

#include "support/screenshot.h"
#include "ui/checkpoints_panel.h"

using namespace umf;

class TestCheckpointsPanel : public QObject {
  Q_OBJECT

  static eval::CheckpointResidual residual(const std::string& id, double dz, bool covered = true) {
    eval::CheckpointResidual c;
    c.id = id, c.covered = covered, c.dz_m = dz, c.points = covered ? 250 : 3;
    c.sigma_v_m = 0.015, c.sigma_h_m = 0.01;
    return c;
  }

  static eval::CheckpointReport report(double shift) {
    eval::CheckpointReport r;
    r.residuals = {residual("GCP01", 0.012 + shift), residual("GCP02", -0.08 + shift),
                   residual("GCP03", 0.0, false)};
    auto corner = residual("RC01", 0.02 + shift);
    corner.kind = io::CheckpointKind::Corner;
    corner.horizontal = true;
    corner.dxy = {0.031, -0.012};
    r.residuals.push_back(corner);
    r.figures = eval::accuracyFigures(r.residuals);
    r.warnings.push_back({"checkpoints_too_few", 3, "only 3 checkpoints: ASPRS wants 30"});
    return r;
  }

 private Q_SLOTS:
  void tableAndFiguresShowBothStates() {
    ui::CheckpointsPanel panel;
    panel.resize(900, 320);
    panel.setSource(QStringLiteral("/data/checkpoints.csv"), 4, QString());
    auto snap = std::make_shared<ui::RunSnapshot>();
    snap->checkpoints = report(0.0);
    snap->checkpoints_before = report(0.25);
    panel.setSnapshot(snap);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    auto* table = panel.table();
    QCOMPARE(table->rowCount(), 4);
    using P = ui::CheckpointsPanel;
    QCOMPARE(table->item(0, P::Id)->text(), QStringLiteral("GCP01"));
    QCOMPARE(table->item(0, P::Dz)->text(), QStringLiteral("+0.012"));
    QCOMPARE(table->item(0, P::DzBefore)->text(), QStringLiteral("+0.262"));
    QCOMPARE(table->item(1, P::Dz)->text(), QStringLiteral("-0.080"));
    QCOMPARE(table->item(2, P::Dz)->text(), QStringLiteral("not covered"));
    QCOMPARE(table->item(3, P::DEast)->text(), QStringLiteral("+0.031"));
    QCOMPARE(table->item(3, P::DNorth)->text(), QStringLiteral("-0.012"));
    QCOMPARE(table->item(0, P::DEast)->text(), QStringLiteral("—"));
    // Map below the checkpoint is blue, above it red, on it nearly white.
    const QColor below = table->item(1, P::Dz)->background().color();
    const QColor above = P::dzColor(0.08);
    QVERIFY2(below.blue() == 255 && below.red() < 170, qPrintable(below.name()));
    QVERIFY(above.red() == 255 && above.blue() < 80);
    QVERIFY(P::dzColor(0.001).green() > 240);
    // The figures: RMSE_V over the three covered residuals, of both states, and the warning.
    const auto& f = snap->checkpoints->figures;
    QCOMPARE(f.count_v, size_t(3));
    const QString text = panel.summary()->text();
    QVERIFY2(text.contains(QStringLiteral("RMSE_V %1 m over 3").arg(f.rmse_v_m, 0, 'f', 3)),
             qPrintable(text));
    QVERIFY2(text.contains(QStringLiteral("before the last step: RMSE_V %1")
                               .arg(snap->checkpoints_before->figures.rmse_v_m, 0, 'f', 3)),
             qPrintable(text));
    QVERIFY(text.contains(QStringLiteral("ASPRS wants 30")));
    test::grabAndSave(&panel, QStringLiteral("checkpoints_panel"));
  }

  // The accuracy class the user tests against: the verdict per component, and an edit emits it.
  void theAccuracyClassGivesAVerdict() {
    ui::CheckpointsPanel panel;
    auto snap = std::make_shared<ui::RunSnapshot>();
    snap->checkpoints = report(0.0);
    panel.setSnapshot(snap);
    const double rmse_v_cm = 100.0 * snap->checkpoints->figures.rmse_v_m;
    QVERIFY(!panel.summary()->text().contains(QStringLiteral("class")));
    panel.setAccuracyClass(std::ceil(rmse_v_cm) / 100.0, 0.0);
    QVERIFY2(
        panel.summary()->text().contains(
            QStringLiteral("RMSE_V meets the %1 cm class").arg(std::ceil(rmse_v_cm), 0, 'f', 1)),
        qPrintable(panel.summary()->text()));
    panel.setAccuracyClass(std::floor(rmse_v_cm) / 100.0 - 0.005, 0.0);
    QVERIFY(panel.summary()->text().contains(QStringLiteral("RMSE_V does not meet")));
    QSignalSpy chosen(&panel, &ui::CheckpointsPanel::accuracyClassChanged);
    auto* box = panel.findChild<QDoubleSpinBox*>(QStringLiteral("accuracyClassV"));
    QVERIFY(box);
    box->setValue(7.5);
    Q_EMIT box->editingFinished();
    QCOMPARE(chosen.count(), 1);
    QCOMPARE(chosen.first().at(0).toDouble(), 0.075);
  }

  void aMissingEvaluationSaysWhy() {
    ui::CheckpointsPanel panel;
    auto snap = std::make_shared<ui::RunSnapshot>();
    snap->checkpoint_error = QStringLiteral("not evaluated: the map is not georeferenced yet");
    panel.setSnapshot(snap);
    QCOMPARE(panel.table()->rowCount(), 0);
    QVERIFY(panel.summary()->text().contains(QStringLiteral("not georeferenced")));
    panel.setSource(QStringLiteral("/x/bad.csv"), 0, QStringLiteral("line 3: not a number"));
    QVERIFY(panel.findChild<QLabel*>(QStringLiteral("checkpointSource"))
                ->text()
                .contains(QStringLiteral("line 3: not a number")));
  }
};

QTEST_MAIN(TestCheckpointsPanel)
#include "test_checkpoints_panel.moc"
