// The loop review table: loops are named by session-relative times (absolute times in the
// tooltip), and the keyboard reviews them: A accept / R reject (each moves on), U clears the
// decision, J / K move, Enter asks for the pair in the viewport. Decisions land in the project
// as undoable commands, and a refill (a recomputation's new snapshot) keeps the current loop.
#include <QSignalSpy>
#include <QTableWidget>
#include <QUndoStack>
#include <QtTest>

#include "support/screenshot.h"
#include "ui/loop_text.h"
#include "ui/loops_panel.h"
#include "ui/project_document.h"

using namespace umf;

class TestLoopsPanel : public QObject {
  Q_OBJECT

  static constexpr double kStart1 = 1712345550.0, kStart2 = 1712349000.0;

  static graph::Loop loop(int a, int b, double t_a, double t_b, bool accepted) {
    graph::Loop l;
    l.session_a = a, l.session_b = b, l.time_a = t_a, l.time_b = t_b;
    l.kind = a == b ? graph::LoopKind::Intra : graph::LoopKind::Inter;
    l.accepted = accepted;
    l.reason = accepted ? "" : "RANSAC: off the pair's transform";
    l.votes = 12, l.icp_fitness = 0.9, l.icp_rmse_m = 0.04;
    return l;
  }

  static std::shared_ptr<ui::RunSnapshot> snapshot() {
    auto s = std::make_shared<ui::RunSnapshot>();
    s->reached = pipeline::Stage::SceneGraph;
    s->session_names = {QStringLiteral("flight-01"), QStringLiteral("flight-02")};
    s->session_ids = {1, 2};
    s->session_start_s = {kStart1, kStart2};
    s->loops = {loop(0, 1, kStart1 + 61.7, kStart2 + 12.34, true),
                loop(0, 1, kStart1 + 80.0, kStart2 + 30.0, true),
                loop(0, 0, kStart1 + 20.0, kStart1 + 140.0, false),
                loop(0, 1, kStart1 + 200.0, kStart2 + 150.0, true)};
    return s;
  }

  static const project::LoopDecision* decisionOn(const ui::ProjectDocument& doc,
                                                 const ui::RunSnapshot& s, int index) {
    const auto key = ui::loopDecision(s, size_t(index), project::LoopVerdict::Accept);
    for (const auto& d : doc.project().loop_decisions)
      if (d.sameLoop(key)) return &d;
    return nullptr;
  }

 private Q_SLOTS:
  void loopsAreNamedBySessionRelativeTime() {
    ui::ProjectDocument doc;
    ui::LoopsPanel panel(&doc, nullptr);
    const auto s = snapshot();
    panel.setSnapshot(s);
    QCOMPARE(panel.visibleRows(), 4);
    const auto* name = panel.table()->item(0, 0);
    QCOMPARE(name->text(), QStringLiteral("flight-01 +61.7 s ↔ flight-02 +12.3 s"));
    QVERIFY2(name->toolTip().contains(QStringLiteral("1712345611.700")),
             qPrintable(name->toolTip()));
    QVERIFY2(name->toolTip().contains(QStringLiteral("1712349012.340")),
             qPrintable(name->toolTip()));
    QCOMPARE(panel.table()->item(2, 0)->text(),
             QStringLiteral("flight-01 +20.0 s ↔ flight-01 +140.0 s"));
  }

  void keyboardReviewDecidesAndMoves() {
    ui::ProjectDocument doc;
    ui::LoopsPanel panel(&doc, nullptr);
    panel.resize(900, 300);
    const auto s = snapshot();
    panel.setSnapshot(s);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    auto* table = panel.table();
    table->setFocus();
    QSignalSpy shown(&panel, &ui::LoopsPanel::showLoopSubmaps);

    table->setCurrentCell(0, 0);
    QCOMPARE(panel.currentLoop(), 0);
    QTest::keyClick(table, Qt::Key_A);
    const auto* accepted = decisionOn(doc, *s, 0);
    QVERIFY(accepted && accepted->verdict == project::LoopVerdict::Accept);
    QCOMPARE(panel.currentLoop(), 1);  // moved on

    QTest::keyClick(table, Qt::Key_R);
    const auto* rejected = decisionOn(doc, *s, 1);
    QVERIFY(rejected && rejected->verdict == project::LoopVerdict::Reject);
    QCOMPARE(panel.currentLoop(), 2);
    QCOMPARE(doc.undoStack()->count(), 2);

    QTest::keyClick(table, Qt::Key_K);
    QCOMPARE(panel.currentLoop(), 1);
    QTest::keyClick(table, Qt::Key_U);
    QVERIFY(!decisionOn(doc, *s, 1));  // the rejection is forgotten
    QVERIFY(decisionOn(doc, *s, 0));   // the acceptance stays
    QCOMPARE(panel.currentLoop(), 1);

    QTest::keyClick(table, Qt::Key_J);
    QTest::keyClick(table, Qt::Key_J);
    QTest::keyClick(table, Qt::Key_J);  // stops at the last loop
    QCOMPARE(panel.currentLoop(), 3);
    QTest::keyClick(table, Qt::Key_Return);
    QCOMPARE(shown.count(), 1);
    QCOMPARE(shown.front().at(0).toInt(), 3);
    QCOMPARE(shown.front().at(1).toBool(), true);
    QCOMPARE(table->selectionModel()->selectedRows().size(), 1);

    // Undo of the whole review: the project is as it was.
    while (doc.undoStack()->canUndo()) doc.undoStack()->undo();
    QVERIFY(doc.project().loop_decisions.empty());
    test::grabAndSave(&panel, QStringLiteral("loops_panel_keyboard_review"));
  }

  void aRefillKeepsTheCurrentLoop() {
    ui::ProjectDocument doc;
    ui::LoopsPanel panel(&doc, nullptr);
    panel.setSnapshot(snapshot());
    panel.table()->setCurrentCell(0, 0);
    QTest::keyClick(panel.table(), Qt::Key_J);
    QCOMPARE(panel.currentLoop(), 1);
    // A recomputation returns the loops in another order: the same loop stays current.
    auto reordered = snapshot();
    std::reverse(reordered->loops.begin(), reordered->loops.end());
    panel.setSnapshot(reordered);
    QCOMPARE(panel.table()->currentRow(), 2);
    QCOMPARE(panel.currentLoop(), 2);
    QCOMPARE(reordered->loops[2].time_a, snapshot()->loops[1].time_a);
  }
};

QTEST_MAIN(TestLoopsPanel)
#include "test_loops_panel.moc"
