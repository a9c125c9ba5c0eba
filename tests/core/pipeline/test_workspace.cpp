#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>

#include "pipeline/workspace.h"
#include "project/project.h"
#include "sim/survey.h"

using namespace umf;

// Opening a project: sessions, RTK alignment, preview; the result cache; bad sessions.
class TestWorkspace : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::string project_;

 private Q_SLOTS:
  void initTestCase() {
    auto survey = sim::simulateSurvey(*sim::preset("small"),
                                      {.seed = 5, .sessions = 2, .write_reference_map = false},
                                      dir_.path().toStdString());
    QVERIFY(survey);
    project::Project p;
    for (const auto& s : survey->sessions)
      p.sessions.push_back({s.folder, s.id, true, 0, false, false, ""});
    p.sessions.push_back(
        {dir_.path().toStdString() + "/missing-flight", 3, true, 0, false, false, ""});
    project_ = dir_.path().toStdString() + "/p.umf.json";
    QVERIFY(project::saveProject(p, project_));
  }

  void opensGoodSessionsAndReportsTheBadOne() {
    auto w = pipeline::openWorkspace(project_);
    QVERIFY2(w, w ? "" : w.error().describe().c_str());
    QCOMPARE(w->sessions.size(), size_t(2));
    QCOMPARE(w->errors.size(), size_t(1));
    QVERIFY(
        QString::fromStdString(w->errors[0]).contains("missing-flight: no such session folder"));
    QVERIFY(w->origin.has_value());
    QVERIFY(w->preview.size() > 10000);
    QVERIFY(w->preview.hasSession());
    for (size_t k = 0; k < w->rtk.size(); ++k) {
      QVERIFY(w->rtk[k].ok);
      QVERIFY(!w->rtk_from_cache[k]);
      QCOMPARE(w->summaries[k].scans, w->sessions[k].scanCount());
      QVERIFY(w->summaries[k].fixed_share > 0.5);
    }
  }

  void reopeningReadsTheCache() {
    auto first = pipeline::openWorkspace(project_);
    auto again = pipeline::openWorkspace(project_);
    QVERIFY(first && again);
    for (size_t k = 0; k < again->rtk.size(); ++k) {
      QVERIFY(again->rtk_from_cache[k]);
      QCOMPARE(again->rtk[k].offset_s, first->rtk[k].offset_s);
      QVERIFY(again->rtk[k].T_root_enu.isApprox(first->rtk[k].T_root_enu, 1e-12));
      QCOMPARE(again->rtk[k].predictions.size(), first->rtk[k].predictions.size());
      QVERIFY((again->rtk[k].predictions[100].mean - first->rtk[k].predictions[100].mean).norm() <
              1e-9);
      QVERIFY(again->project.caches.count("rtk/" + std::to_string(again->sessions[k].info.id)));
    }
    // Changing an input invalidates that session's cache only.
    const std::string rtk_csv = again->sessions[0].folder + "/rtk.csv";
    std::ofstream(rtk_csv, std::ios::app) << "";
    std::filesystem::last_write_time(rtk_csv, std::filesystem::file_time_type::clock::now());
    auto third = pipeline::openWorkspace(project_);
    QVERIFY(third);
    QVERIFY(!third->rtk_from_cache[0]);
    QVERIFY(third->rtk_from_cache[1]);
  }
};

QTEST_APPLESS_MAIN(TestWorkspace)
#include "test_workspace.moc"
