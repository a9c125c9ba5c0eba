// The workspace at three real screen sizes (1366 × 768, 1920 × 1080, 2560 × 1440): the window
// fits the screen with its status bar and Cancel on it, every dock holds its content (a panel
// taller than its dock scrolls), and no chart's axis title or tick label is elided. The small
// project is open (sessions, RTK alignment) and its scene graph and RTK stages have run, so
// the panels have real content. Saves one PNG per size and per dock group.
#include <QAbstractScrollArea>
#include <QChart>
#include <QDockWidget>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsTextItem>
#include <QPushButton>
#include <QScrollArea>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>

#include "support/gui_test.h"
#include "support/screenshot.h"
#include "support/small_project.h"
#include "ui/engine_controller.h"
#include "ui/main_window.h"
#include "ui/pipeline_controller.h"
#include "widgets/series_plot.h"

using namespace umf;
using namespace umf::ui;

namespace {
constexpr int kTimeoutMs = 240000;

bool inside(const QRect& outer, const QRect& inner) {
  return outer.adjusted(-1, -1, 1, 1).contains(inner);
}

QString rectText(const QRect& r) {
  return QStringLiteral("%1,%2 %3×%4").arg(r.x()).arg(r.y()).arg(r.width()).arg(r.height());
}

// Every text a chart has laid out (titles, axis titles, tick labels, legend).
QStringList chartTexts(widgets::SeriesPlot* plot) {
  QStringList texts;
  for (auto* item : plot->scene()->items()) {
    if (!item->isVisible()) continue;
    if (auto* t = dynamic_cast<QGraphicsTextItem*>(item)) texts << t->toPlainText();
    if (auto* t = dynamic_cast<QGraphicsSimpleTextItem*>(item)) texts << t->text();
  }
  return texts;
}
}  // namespace

class TestLayouts : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString project_path_;

  void checkAtSize(const QSize& screen) {
    const QString tag = QStringLiteral("%1x%2").arg(screen.width()).arg(screen.height());
    MainWindow w;
    w.fitToScreen(QRect(QPoint(0, 0), screen));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openProject(project_path_);
    QTRY_VERIFY_WITH_TIMEOUT(w.workspace() != nullptr && !w.engine()->busy(), kTimeoutMs);
    QVERIFY(w.pipeline()->runStage(pipeline::Stage::Rtk));
    QTRY_VERIFY_WITH_TIMEOUT(w.pipeline()->snapshot() && !w.engine()->busy(), kTimeoutMs);
    QTest::qWait(300);

    // The window fits the screen, however much its docks would like.
    QVERIFY2(w.width() <= screen.width() && w.height() <= screen.height(),
             qPrintable(tag + QStringLiteral(": window ") + rectText(w.geometry())));
    QVERIFY2(w.minimumSizeHint().height() <= screen.height() &&
                 w.minimumSizeHint().width() <= screen.width(),
             qPrintable(tag + QStringLiteral(": minimum %1×%2")
                                  .arg(w.minimumSizeHint().width())
                                  .arg(w.minimumSizeHint().height())));
    // The status bar and its Cancel are on screen.
    QVERIFY(inside(w.rect(), w.statusBar()->geometry()));
    auto* cancel = w.findChild<QToolButton*>(QStringLiteral("cancel"));
    QVERIFY(cancel);
    cancel->setVisible(true);
    QTest::qWait(50);
    const QRect cancel_rect(cancel->mapTo(&w, QPoint(0, 0)), cancel->size());
    QVERIFY2(inside(w.rect(), cancel_rect),
             qPrintable(tag + QStringLiteral(": cancel at ") + rectText(cancel_rect)));
    cancel->setVisible(false);

    // Raise each dock in turn: its content fits it, and every chart shown reads in full.
    const auto docks = w.findChildren<QDockWidget*>();
    QVERIFY(docks.size() >= 8);
    for (auto* dock : docks) {
      dock->raise();
      QTest::qWait(120);
      if (!dock->widget()->isVisible()) continue;  // a tab behind the raised one
      auto* content = dock->widget();
      QVERIFY2(inside(dock->rect(), content->geometry()),
               qPrintable(tag + " " + dock->objectName() + ": content " +
                          rectText(content->geometry()) + " in " + rectText(dock->rect())));
      // A panel needing more room than its dock has is in a scroll area, not squeezed.
      if (!qobject_cast<QAbstractScrollArea*>(content)) {
        const QSize need = content->minimumSizeHint();
        QVERIFY2(need.height() <= content->height() + 2 && need.width() <= content->width() + 2,
                 qPrintable(tag + " " + dock->objectName() +
                            QStringLiteral(": needs %1×%2, has %3×%4")
                                .arg(need.width())
                                .arg(need.height())
                                .arg(content->width())
                                .arg(content->height())));
      }
      for (auto* plot : content->findChildren<widgets::SeriesPlot*>()) {
        if (!plot->isVisible()) continue;
        for (const QString& text : chartTexts(plot))
          QVERIFY2(!text.contains(QChar(0x2026)) && !text.contains(QStringLiteral("...")),
                   qPrintable(tag + " " + plot->objectName() + ": elided '" + text + "'"));
      }
      test::grabAndSave(&w, QStringLiteral("layout_%1_%2").arg(tag, dock->objectName()));
    }
  }

 private Q_SLOTS:
  void initTestCase() {
    test::isolateGuiTest(QStringLiteral("test_layouts"));
    QVERIFY(dir_.isValid());
    std::string error;
    project_path_ = test::makeSmallProject(dir_.path(), error);
    QVERIFY2(!project_path_.isEmpty(), error.c_str());
  }

  void firstStartFitsTheScreen() {
    MainWindow w;
    const QRect available = w.screen()->availableGeometry();
    QVERIFY2(w.width() <= available.width() && w.height() <= available.height(),
             qPrintable(rectText(w.geometry()) + " on " + rectText(available)));
    QVERIFY(w.width() >= available.width() * 0.8 || w.width() == 1024);
  }

  void laptop1366x768() { checkAtSize({1366, 768}); }
  void fullHd1920x1080() { checkAtSize({1920, 1080}); }
  void qhd2560x1440() { checkAtSize({2560, 1440}); }
};

QTEST_MAIN(TestLayouts)
#include "test_layouts.moc"
