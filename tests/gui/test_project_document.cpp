// Every user decision through the project document's undo stack, checked the way Kdenlive
// checks its timeline model: a long mixed sequence of decisions, then undo to the start, redo
// to the end and undo to the start again, and after every single step the project must equal
// the one recorded at that point of the forward pass and pass its own consistency check.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <fstream>
#include <random>
#include <sstream>

#include "support/gui_test.h"
#include "ui/project_document.h"

using namespace umf;

namespace {

// The project as its file holds it: the state the test compares.
std::string fileText(const project::Project& p, const QString& dir) {
  const std::string path = (dir + QStringLiteral("/state.umf.json")).toStdString();
  if (!project::saveProject(p, path)) return "(not saved)";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

project::Project threeSessions(const QString& dir) {
  project::Project p;
  p.name = "undo-redo";
  for (int id = 1; id <= 3; ++id) {
    project::SessionEntry s;
    s.id = id;
    s.path = (dir + QStringLiteral("/flight-0%1").arg(id)).toStdString();
    p.sessions.push_back(s);
  }
  return p;
}

// One decision drawn from every kind the GUI makes.
void randomDecision(ui::ProjectDocument& doc, std::mt19937& rng) {
  const int session = std::uniform_int_distribution<int>(1, 3)(rng);
  const double t = 10.0 * std::uniform_int_distribution<int>(1, 4)(rng);
  switch (std::uniform_int_distribution<int>(0, 8)(rng)) {
    case 0: {
      project::LoopDecision d;
      d.session_a = 1, d.session_b = session, d.time_a = t, d.time_b = t + 5;
      d.verdict = rng() % 2 ? project::LoopVerdict::Accept : project::LoopVerdict::Reject;
      doc.setLoopDecision(d, QStringLiteral("loop decision"));
      break;
    }
    case 1: {
      project::LoopDecision d;
      d.session_a = 1, d.session_b = session, d.time_a = t, d.time_b = t + 5;
      doc.clearLoopDecision(d, QStringLiteral("clear loop decision"));
      break;
    }
    case 2:
      doc.setParameter(QStringLiteral("fine"), QStringLiteral("max_iterations"),
                       double(std::uniform_int_distribution<int>(1, 8)(rng)), false);
      break;
    case 3:
      doc.setParameter(QStringLiteral("rtk"), QStringLiteral("use_rtk"), double(rng() % 2), true);
      break;
    case 4:
      doc.setSessionFixed(session, rng() % 2);
      break;
    case 5:
      doc.setSessionVisible(session, rng() % 2);
      break;
    case 6:
      doc.setSessionColor(session, uint32_t(rng() % 0xffffff));
      break;
    case 7:
      doc.setSessionForceRtk(session, rng() % 2);
      break;
    default: {
      project::ExportSettings e;
      e.ply = rng() % 2, e.per_session = rng() % 2, e.class_rmse_v_m = 0.05 * double(rng() % 3);
      doc.setExportSettings(e);
      break;
    }
  }
}

}  // namespace

class TestProjectDocument : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void initTestCase() { test::isolateGuiTest(QStringLiteral("test_project_document")); }

  void undoRedoUndoVisitsEveryRecordedState() {
    QTemporaryDir dir;
    ui::ProjectDocument doc;
    doc.reset(threeSessions(dir.path()), QString());
    QUndoStack* stack = doc.undoStack();
    // states[i]: the project after the i-th command on the stack (0: as opened). A command
    // that merges into the previous one (the same parameter edited twice) replaces its state.
    std::vector<std::string> states = {fileText(doc.project(), dir.path())};
    std::mt19937 rng(20261218);
    for (int step = 0; step < 60; ++step) {
      randomDecision(doc, rng);
      states.resize(size_t(stack->index()) + 1);
      states.back() = fileText(doc.project(), dir.path());
      QVERIFY2(doc.project().checkConsistency().empty(), doc.project().checkConsistency().c_str());
    }
    const int commands = stack->index();
    QVERIFY2(commands >= 30, qPrintable(QString::number(commands)));  // mostly real changes
    QVERIFY(doc.isModified());
    QSignalSpy changed(&doc, &ui::ProjectDocument::changed);

    auto expectState = [&](int index, const char* pass) {
      QCOMPARE(stack->index(), index);
      QVERIFY2(fileText(doc.project(), dir.path()) == states[size_t(index)],
               qPrintable(QStringLiteral("%1: state %2 differs").arg(pass).arg(index)));
      QVERIFY2(doc.project().checkConsistency().empty(), pass);
    };
    for (int i = commands - 1; i >= 0; --i) {
      stack->undo();
      expectState(i, "first undo");
    }
    QVERIFY(!doc.isModified());
    for (int i = 1; i <= commands; ++i) {
      stack->redo();
      expectState(i, "redo");
    }
    QVERIFY(doc.isModified());
    for (int i = commands - 1; i >= 0; --i) {
      stack->undo();
      expectState(i, "second undo");
    }
    QVERIFY(!doc.isModified());
    // Every undo and redo told the pipeline what changed.
    QCOMPARE(changed.count(), 3 * commands);
  }
};

QTEST_MAIN(TestProjectDocument)
#include "test_project_document.moc"
