#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "project/project.h"

using namespace umf;
using namespace umf::project;
namespace fs = std::filesystem;

namespace {
Project sample(const fs::path& root) {
  Project p;
  p.name = "survey";
  p.sessions = {{(root / "data" / "flight-01").string(), 1, true, 0, false, false, ""},
                {(root / "data" / "flight-02").string(), 2, false, 0x00ff00, true, true, ""}};
  p.parameters["scene_graph"]["keyframe_distance_m"] = 5.0;
  p.parameters["rtk"]["use_time_alignment"] = true;
  p.parameters["export"]["crs"] = std::string("enu");
  LoopDecision reject{
      1, 2, 100.5, 2200.25, LoopVerdict::Reject, Eigen::Matrix4d::Identity(), "folds the roof"};
  LoopDecision manual{1, 1, 110.0, 150.0, LoopVerdict::AddManual, Eigen::Matrix4d::Identity(), ""};
  manual.T_a_b(0, 3) = 1.5, manual.T_a_b(1, 2) = -0.25;
  p.loop_decisions = {reject, manual};
  p.enu_origin = io::Geodetic{22.5, 113.9, 40.0};
  p.caches["scene_graph"] = {hashText("inputs"), "cache/scene_graph.json"};
  p.checkpoints_path = (root / "data" / "checkpoints.csv").string();
  p.export_settings.class_rmse_v_m = 0.05, p.export_settings.class_rmse_h_m = 0.1;
  return p;
}
}  // namespace

class TestProject : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root() const { return fs::path(tmp_.path().toStdString()); }

 private Q_SLOTS:
  void roundTripKeepsEverything() {
    const auto path = (root() / "a.umf.json").string();
    const Project p = sample(root());
    QVERIFY(saveProject(p, path));
    QVERIFY(!fs::exists(path + ".tmp"));
    auto back = loadProject(path);
    QVERIFY2(back, back ? "" : back.error().describe().c_str());
    QCOMPARE(back->sessions.size(), size_t(2));
    QCOMPARE(back->sessions[1].path, p.sessions[1].path);
    QCOMPARE(back->sessions[1].visible, false);
    QCOMPARE(back->sessions[1].fixed, true);
    QCOMPARE(back->sessions[0].force_rtk, false);
    QCOMPARE(back->sessions[1].force_rtk, true);  // the user kept a rejected RTK
    QCOMPARE(back->sessions[1].color, 0x00ff00u);
    QCOMPARE(std::get<double>(back->parameters["scene_graph"]["keyframe_distance_m"]), 5.0);
    QCOMPARE(std::get<bool>(back->parameters["rtk"]["use_time_alignment"]), true);
    QCOMPARE(std::get<std::string>(back->parameters["export"]["crs"]), std::string("enu"));
    QCOMPARE(back->loop_decisions.size(), size_t(2));
    QVERIFY(back->loop_decisions[0].sameLoop(p.loop_decisions[0]));
    QCOMPARE(back->loop_decisions[0].note, std::string("folds the roof"));
    QCOMPARE(back->loop_decisions[1].verdict, LoopVerdict::AddManual);
    QCOMPARE(back->loop_decisions[1].T_a_b, p.loop_decisions[1].T_a_b);
    QCOMPARE(back->enu_origin->lat_deg, 22.5);
    QCOMPARE(back->caches["scene_graph"].input_hash, hashText("inputs"));
    QCOMPARE(back->checkpoints_path, p.checkpoints_path);
    QCOMPARE(back->export_settings.class_rmse_v_m, 0.05);
    QCOMPARE(back->export_settings.class_rmse_h_m, 0.1);
  }

  void aNegativeAccuracyClassIsRefused() {
    const auto path = (root() / "class.umf.json").string();
    Project p = sample(root());
    p.export_settings.class_rmse_v_m = -0.05;
    QVERIFY(saveProject(p, path));
    auto back = loadProject(path);
    QVERIFY(!back);
    QVERIFY2(QString::fromStdString(back.error().describe()).contains("class_rmse_v_m"),
             back.error().describe().c_str());
  }

  void pathsAreRelativeSoAMovedProjectStillOpens() {
    const fs::path a = root() / "move" / "one";
    fs::create_directories(a);
    Project p = sample(a);
    QVERIFY(saveProject(p, (a / "p.umf.json").string()));
    std::ifstream in(a / "p.umf.json");
    const auto j = nlohmann::json::parse(in);
    QCOMPARE(j["sessions"][0]["path"].get<std::string>(), std::string("data/flight-01"));
    const fs::path b = root() / "moved";
    fs::rename(a, b);
    auto back = loadProject((b / "p.umf.json").string());
    QVERIFY(back);
    QCOMPARE(back->sessions[0].path, (b / "data" / "flight-01").lexically_normal().string());
    QCOMPARE(j["checkpoints"].get<std::string>(), std::string("data/checkpoints.csv"));
    QCOMPARE(back->checkpoints_path, (b / "data" / "checkpoints.csv").lexically_normal().string());
  }

  void schemaOneIsMigrated() {
    const auto path = root() / "old.umf.json";
    std::ofstream(path) << R"({"schema_version": 1, "name": "old", "sessions": ["s1", "s2"]})";
    auto p = loadProject(path.string());
    QVERIFY2(p, p ? "" : p.error().describe().c_str());
    QCOMPARE(p->sessions.size(), size_t(2));
    QCOMPARE(p->sessions[1].id, 2);
    QCOMPARE(p->sessions[1].path, (root() / "s2").lexically_normal().string());
  }

  void newerSchemaIsAClearError() {
    const auto path = root() / "new.umf.json";
    std::ofstream(path) << R"({"schema_version": 99, "sessions": []})";
    auto p = loadProject(path.string());
    QVERIFY(!p);
    QCOMPARE(p.error().code, ErrorCode::UnsupportedVersion);
    QVERIFY(QString::fromStdString(p.error().describe()).contains("project schema 99 is newer"));
  }

  void unknownKeysAreKept() {
    const auto path = root() / "extra.umf.json";
    std::ofstream(path)
        << R"({"schema_version": 2, "sessions": [{"path": "s", "id": 1, "tag": "north"}],
                               "future_feature": {"on": true}})";
    auto p = loadProject(path.string());
    QVERIFY(p);
    QVERIFY(saveProject(*p, path.string()));
    std::ifstream in(path);
    const auto j = nlohmann::json::parse(in);
    QCOMPARE(j["future_feature"]["on"].get<bool>(), true);
    QCOMPARE(j["sessions"][0]["tag"].get<std::string>(), std::string("north"));
  }

  void inconsistentProjectsAreRefused() {
    Project p = sample(root());
    p.sessions[1].id = 1;
    auto saved = saveProject(p, (root() / "dup.umf.json").string());
    QVERIFY(!saved);
    QVERIFY(QString::fromStdString(saved.error().message).contains("session id 1 is used twice"));
    p = sample(root());
    p.loop_decisions[0].session_b = 7;
    QVERIFY(QString::fromStdString(p.checkConsistency()).contains("session 7"));
    QCOMPARE(sample(root()).nextFreeSessionId(), 3);
  }

  void failedSaveLeavesTheOldFileIntact() {
    const fs::path folder = root() / "ro";
    fs::create_directories(folder);
    const auto path = (folder / "p.umf.json").string();
    QVERIFY(saveProject(sample(root()), path));
    const auto before = fs::file_size(path);
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
    Project changed = sample(root());
    changed.name = "changed";
    auto result = saveProject(changed, path);
    fs::permissions(folder, fs::perms::owner_all);
    if (geteuid() != 0) {  // root ignores directory permissions
      QVERIFY(!result);
      QCOMPARE(fs::file_size(path), before);
      QCOMPARE(loadProject(path)->name, std::string("survey"));
    }
  }

  void autosaveOffersRecovery() {
    const auto path = (root() / "auto.umf.json").string();
    QVERIFY(saveProject(sample(root()), path));
    QVERIFY(!hasRecovery(path));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    Project edited = sample(root());
    edited.loop_decisions.pop_back();
    QVERIFY(autosave(edited, path));
    QVERIFY(hasRecovery(path));
    auto recovered = loadProject(autosavePath(path));
    QVERIFY(recovered);
    QCOMPARE(recovered->loop_decisions.size(), size_t(1));
    QCOMPARE(recovered->sessions[0].path, sample(root()).sessions[0].path);
    discardRecovery(path);
    QVERIFY(!hasRecovery(path));
  }

  void hashIsStableAndSensitive() {
    QCOMPARE(hashText(""), std::string("cbf29ce484222325"));
    QVERIFY(hashText("a") != hashText("b"));
  }

  void badJsonNamesTheFile() {
    const auto path = root() / "broken.umf.json";
    std::ofstream(path) << "{ \"sessions\": [";
    auto p = loadProject(path.string());
    QVERIFY(!p);
    QVERIFY(QString::fromStdString(p.error().describe()).contains("broken.umf.json: invalid JSON"));
  }
};

QTEST_APPLESS_MAIN(TestProject)
#include "test_project.moc"
