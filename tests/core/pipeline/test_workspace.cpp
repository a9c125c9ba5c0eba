#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>

#include "pipeline/parameters.h"
#include "pipeline/run.h"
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
    for (size_t k = 0; k < w->own_rtk.sessions.size(); ++k) {
      QVERIFY(w->own_rtk.sessions[k].ok);
      QVERIFY(!w->own_rtk.from_cache[k]);
      QCOMPARE(w->summaries[k].scans, w->sessions[k].scanCount());
      QVERIFY(w->summaries[k].fixed_share > 0.5);
    }
  }

  void reopeningReadsTheCache() {
    auto first = pipeline::openWorkspace(project_);
    auto again = pipeline::openWorkspace(project_);
    QVERIFY(first && again);
    for (size_t k = 0; k < again->own_rtk.sessions.size(); ++k) {
      QVERIFY(again->own_rtk.from_cache[k]);
      QCOMPARE(again->own_rtk.sessions[k].offset_s, first->own_rtk.sessions[k].offset_s);
      QVERIFY(again->own_rtk.sessions[k].T_root_enu.isApprox(first->own_rtk.sessions[k].T_root_enu,
                                                             1e-12));
      QCOMPARE(again->own_rtk.sessions[k].predictions.size(),
               first->own_rtk.sessions[k].predictions.size());
      QVERIFY((again->own_rtk.sessions[k].predictions[100].mean -
               first->own_rtk.sessions[k].predictions[100].mean)
                  .norm() < 1e-9);
      QVERIFY(again->project.caches.count("rtk/" + std::to_string(again->sessions[k].info.id)));
    }
    // Changing an input invalidates that session's cache only.
    const std::string rtk_csv = again->sessions[0].folder + "/rtk.csv";
    std::ofstream(rtk_csv, std::ios::app) << "";
    std::filesystem::last_write_time(rtk_csv, std::filesystem::file_time_type::clock::now());
    auto third = pipeline::openWorkspace(project_);
    QVERIFY(third);
    QVERIFY(!third->own_rtk.from_cache[0]);
    QVERIFY(third->own_rtk.from_cache[1]);
  }

  // The own-frame RTK alignment is made once: a run given the workspace's (read from the cache
  // here) does not align again, a run given only the cache folder reads it, and both place the
  // RTK in the root frame exactly as a run that aligns afresh.
  void theRunReusesTheWorkspacesAlignment() {
    auto ws = pipeline::openWorkspace(project_);
    QVERIFY(ws);
    for (size_t k = 0; k < ws->sessions.size(); ++k) QVERIFY(ws->own_rtk.from_cache[k]);
    auto options = pipeline::runOptionsFor(ws->project, ws->sessions);
    QVERIFY(options);
    options->until = pipeline::Stage::Rtk;
    auto fresh = pipeline::runPipeline(ws->sessions, *options);
    auto given_options = *options;
    given_options.precomputed_own_rtk = &ws->own_rtk;
    auto given = pipeline::runPipeline(ws->sessions, given_options);
    auto cached_options = *options;
    cached_options.rtk_cache_dir = pipeline::projectCacheDir(project_);
    auto cached = pipeline::runPipeline(ws->sessions, cached_options);
    QVERIFY(fresh && given && cached);
    auto aligned = [](const pipeline::RunResult& r) {
      for (const auto& t : r.stage_timings)
        if (t.name == "scene_graph/own_frame_rtk") return true;
      return false;
    };
    QVERIFY(aligned(*fresh));
    QVERIFY(!aligned(*given));  // taken as given
    for (size_t k = 0; k < ws->sessions.size(); ++k) {
      QVERIFY(!fresh->own_rtk.from_cache[k] && cached->own_rtk.from_cache[k]);
      for (const auto* r : {&*given, &*cached}) {
        QVERIFY(r->rtk[k].ok);
        QCOMPARE(r->rtk[k].offset_s, fresh->rtk[k].offset_s);
        QVERIFY(r->rtk[k].T_root_enu.isApprox(fresh->rtk[k].T_root_enu, 1e-9));
        QVERIFY((r->rtk[k].mean_root[100] - fresh->rtk[k].mean_root[100]).norm() < 1e-6);
      }
    }
  }
};

QTEST_APPLESS_MAIN(TestWorkspace)
#include "test_workspace.moc"
