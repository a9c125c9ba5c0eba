// Settings → Language retranslates the open windows at once: menus, dock titles, panel
// buttons, table headers, combo boxes, the stage hint, the Undo action and an open export
// dialog turn Chinese without a restart, and back to English; dynamic rows (loop status) too.
#include <QAbstractButton>
#include <QComboBox>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QMenuBar>
#include <QSettings>
#include <QStandardPaths>
#include <QTableWidget>
#include <QtTest>
#include <map>

#include "support/gui_test.h"
#include "support/screenshot.h"
#include "ui/export_dialog.h"
#include "ui/language.h"
#include "ui/loops_panel.h"
#include "ui/main_window.h"
#include "ui/optimisation_panel.h"
#include "ui/preferences_dialog.h"
#include "ui/sessions_panel.h"
#include "widgets/point_cloud_viewport.h"

using namespace umf;

namespace {

// Every text a user reads in the window, keyed by where it is shown.
std::map<QString, QString> visibleTexts(const ui::MainWindow& window) {
  std::map<QString, QString> texts;
  int menu_index = 0;
  for (QAction* top : window.menuBar()->actions()) {
    const QString menu_key = QStringLiteral("menu%1").arg(menu_index++);
    texts[menu_key] = top->text();
    if (!top->menu()) continue;
    int item = 0;
    for (QAction* a : top->menu()->actions())
      if (!a->isSeparator() && !a->text().isEmpty())
        texts[menu_key + QStringLiteral("/%1").arg(item++)] = a->text();
  }
  for (auto* dock : window.findChildren<QDockWidget*>())
    texts[QStringLiteral("dock:") + dock->objectName()] = dock->windowTitle();
  for (auto* button : window.findChildren<QAbstractButton*>())
    if (!button->objectName().isEmpty() && !button->text().isEmpty())
      texts[QStringLiteral("button:") + button->objectName()] = button->text();
  return texts;
}

QString header(const QTableWidget* table, int column) {
  return table->horizontalHeaderItem(column) ? table->horizontalHeaderItem(column)->text()
                                             : QString();
}

bool hasLatinWord(const QString& text) {
  static const QRegularExpression word(QStringLiteral("[A-Za-z]{3,}"));
  return word.match(text).hasMatch();
}

}  // namespace

class TestLanguageSwitch : public QObject {
  Q_OBJECT

  static std::shared_ptr<ui::RunSnapshot> loopSnapshot() {
    auto s = std::make_shared<ui::RunSnapshot>();
    s->reached = pipeline::Stage::SceneGraph;
    s->session_names = {QStringLiteral("flight-01"), QStringLiteral("flight-02")};
    s->session_ids = {1, 2};
    s->session_start_s = {1712345550.0, 1712349000.0};
    graph::Loop l;
    l.session_a = 0, l.session_b = 1, l.time_a = 1712345611.7, l.time_b = 1712349012.3;
    l.kind = graph::LoopKind::Inter;
    l.accepted = true, l.votes = 12, l.icp_fitness = 0.9, l.icp_rmse_m = 0.04;
    s->loops = {l};
    return s;
  }

  static void switchTo(const QString& code) {
    QVERIFY(ui::setApplicationLanguage(code));
    QCoreApplication::processEvents();  // the LanguageChange events are posted
    QCoreApplication::processEvents();
  }

 private Q_SLOTS:
  void initTestCase() {
    test::isolateGuiTest(QStringLiteral("test_language_switch"));
    QVERIFY(ui::availableLanguages().contains(QStringLiteral("zh_CN")));
  }

  void openWindowTurnsChineseAndBack() {
    switchTo(QStringLiteral("en"));
    ui::MainWindow window;
    window.resize(1400, 900);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ui::ExportDialog* exporter = window.showExportDialog();
    window.loopsPanel()->setSnapshot(loopSnapshot());
    auto* loops = window.loopsPanel()->table();
    const int status_column = 2;
    QCOMPARE(loops->item(0, status_column)->text(), QStringLiteral("accepted"));

    const auto english = visibleTexts(window);
    QCOMPARE(english.at(QStringLiteral("menu0")), QStringLiteral("&File"));
    QCOMPARE(english.at(QStringLiteral("dock:sessionsDock")), QStringLiteral("Sessions"));
    QCOMPARE(exporter->windowTitle(), QStringLiteral("Export Map and Trajectories"));

    switchTo(QStringLiteral("zh_CN"));
    const auto chinese = visibleTexts(window);
    QCOMPARE(chinese.at(QStringLiteral("menu0")), QStringLiteral("文件(&F)"));
    QCOMPARE(chinese.at(QStringLiteral("dock:sessionsDock")), QStringLiteral("架次"));
    QCOMPARE(chinese.at(QStringLiteral("dock:optimisationDock")), QStringLiteral("优化"));
    QCOMPARE(chinese.at(QStringLiteral("button:runSceneGraph")), QStringLiteral("1. 场景图"));
    // Every menu entry, dock title and named button that carried an English word changed.
    QStringList unchanged;
    for (const auto& [where, text] : english)
      if (hasLatinWord(text) && chinese.at(where) == text && !text.contains(QStringLiteral(".umf")))
        unchanged << where + QStringLiteral(": ") + text;
    QVERIFY2(unchanged.isEmpty(), qPrintable(unchanged.join(QStringLiteral("; "))));
    QVERIFY(!hasLatinWord(header(window.sessionsPanel(), 2)));
    QVERIFY(!hasLatinWord(header(loops, 0)));
    QVERIFY(!hasLatinWord(loops->item(0, status_column)->text()));
    QVERIFY(!hasLatinWord(window.optimisationPanel()->hintText()));
    QVERIFY(!hasLatinWord(window.findChild<QComboBox*>(QStringLiteral("colorMode"))->itemText(0)));
    QVERIFY(!hasLatinWord(window.findChild<QAction*>(QStringLiteral("actionUndo"))->text()));
    QVERIFY(!hasLatinWord(exporter->windowTitle()));
    QVERIFY(!hasLatinWord(window.windowTitle().section(QStringLiteral("["), 0, 0)));
    exporter->hide();
    umf::test::grabAndSave(&window, QStringLiteral("language_zh_CN"));

    switchTo(QStringLiteral("en"));
    const auto back = visibleTexts(window);
    for (const auto& [where, text] : english) QCOMPARE(back.at(where), text);
    QCOMPARE(loops->item(0, status_column)->text(), QStringLiteral("accepted"));
  }

  void preferencesSwitchAtOnce() {
    switchTo(QStringLiteral("en"));
    ui::MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ui::PreferencesDialog dialog(&window);
    auto* language = dialog.findChild<QComboBox*>(QStringLiteral("language"));
    QVERIFY(language);
    language->setCurrentIndex(language->findData(QStringLiteral("zh_CN")));
    dialog.accept();
    QCoreApplication::processEvents();
    QCoreApplication::processEvents();
    QCOMPARE(ui::applicationLanguage(), QStringLiteral("zh_CN"));
    QCOMPARE(QSettings().value(QStringLiteral("ui/language")).toString(), QStringLiteral("zh_CN"));
    QCOMPARE(window.menuBar()->actions().first()->text(), QStringLiteral("文件(&F)"));
    switchTo(QStringLiteral("en"));
    QCOMPARE(window.menuBar()->actions().first()->text(), QStringLiteral("&File"));
  }
};

UMF_GUI_TEST_MAIN(TestLanguageSwitch)
#include "test_language_switch.moc"
