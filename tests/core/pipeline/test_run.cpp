// The whole pipeline on the `small` preset against the simulator's truth: scene graph, RTK
// offsets, coarse and fine accuracy, report.json, an isolated session, cancellation.
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "eval/ground_truth.h"
#include "eval/loop_eval.h"
#include "eval/trajectory_eval.h"
#include "io/session.h"
#include "pipeline/run.h"
#include "pipeline/run_outputs.h"
#include "sim/presets.h"
#include "sim/survey.h"

using namespace umf;

namespace {

// Every sub-stage once, in run order, with times that add up and counts that are the run's.
void checkStageTimings(const nlohmann::json& timings, const pipeline::RunResult& r,
                       const std::vector<io::Session>& sessions_) {
  std::map<std::string, nlohmann::json> by_name;
  std::vector<std::string> order;
  for (const auto& t : timings) {
    const std::string name = t["name"].get<std::string>();
    QVERIFY2(!by_name.count(name), name.c_str());
    by_name[name] = t, order.push_back(name);
    QVERIFY2(t["wall_s"].get<double>() >= 0.0 && t["cpu_s"].get<double>() >= 0.0, name.c_str());
  }
  for (const char* name :
       {"scene_graph", "scene_graph/keyframe_pass", "scene_graph/read_scans",
        "scene_graph/descriptors", "scene_graph/place_recognition", "scene_graph/retrieval",
        "scene_graph/icp_verification", "scene_graph/rtk_prior", "scene_graph/session_graph",
        "scene_graph/root_frame", "rtk", "coarse", "fine/iteration 1", "export"})
    QVERIFY2(by_name.count(name), name);
  QCOMPARE(order.front(), std::string("scene_graph"));
  size_t scans = 0;
  for (const auto& s : sessions_) scans += s.poses.size();
  QCOMPARE(by_name["scene_graph/keyframe_pass"]["items"].get<double>(), double(scans));
  QCOMPARE(by_name["scene_graph/retrieval"]["items"].get<double>(),
           double(r.scene_graph.keyframes.keyframes.size()));
  QCOMPARE(by_name["scene_graph/icp_verification"]["items"].get<double>(),
           double(r.scene_graph.stats.descriptor_verified));
  // The parts lie within their stage's wall time (summed-over-threads parts excepted).
  double parts = 0.0;
  for (const auto& [name, t] : by_name)
    if (name.rfind("scene_graph/", 0) == 0 && !t["summed_over_threads"].get<bool>())
      parts += t["wall_s"].get<double>();
  const double stage = by_name["scene_graph"]["wall_s"].get<double>();
  QVERIFY2(parts <= stage * 1.001 + 1e-3 && parts > 0.8 * stage,
           qPrintable(QString("parts %1 s, stage %2 s").arg(parts).arg(stage)));
  QVERIFY(by_name["scene_graph"]["cpu_s"].get<double>() > 0.0);
  // Memory at each stage's end: resident then ≤ the peak so far; the whole scene graph's peak
  // is at least that of any of its parts (the stage is listed before them but ends after).
  for (const auto& name : order) {
    const auto& t = by_name[name];
    if (t["summed_over_threads"].get<bool>()) continue;
    const double rss = t["rss_mb"].get<double>(), peak = t["peak_rss_mb"].get<double>();
    QVERIFY2(rss > 0.0 && rss <= peak + 1e-9, name.c_str());
    if (name.rfind("scene_graph/", 0) == 0)
      QVERIFY2(peak <= by_name["scene_graph"]["peak_rss_mb"].get<double>() + 1e-9, name.c_str());
  }
  QCOMPARE(by_name["export"]["items"].get<double>(), 0.0);  // no map written here
}

}  // namespace

class TestRun : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::vector<io::Session> sessions_;
  std::vector<eval::GroundTruth> truth_;

  std::vector<io::Session> simulate(const std::string& sub, uint32_t seed, int count) {
    auto preset = sim::preset("small");
    sim::SurveyOptions options;
    options.seed = seed, options.sessions = count, options.write_reference_map = false;
    const std::string out = dir_.path().toStdString() + "/" + sub;
    auto r = sim::simulateSurvey(*preset, options, out);
    if (!r) qFatal("simulate: %s", r.error().describe().c_str());
    std::vector<io::Session> sessions;
    for (const auto& s : r->sessions) sessions.push_back(*io::loadSession(s.folder));
    return sessions;
  }

  // Truth in the project ENU frame of a run.
  std::vector<Trajectory> truthIn(const io::Geodetic& origin) {
    std::vector<Trajectory> out;
    for (const auto& t : truth_) {
      const auto T = eval::enuToEnu(io::EnuFrame(t.enu_origin), io::EnuFrame(origin));
      Trajectory p = t.poses;
      for (auto& x : p) x.T_world_body = T * x.T_world_body;
      out.push_back(std::move(p));
    }
    return out;
  }

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    sessions_ = simulate("survey", 5, 4);
    for (size_t i = 0; i < sessions_.size(); ++i) {
      sessions_[i].info.id = int(i) + 1;
      truth_.push_back(*eval::readGroundTruth(sessions_[i].folder));
    }
  }

  void sceneGraphConnectsEveryOverlappingPairWithoutFalseLoops() {
    auto r = graph::buildSceneGraph(sessions_);
    QVERIFY(r.has_value());
    std::vector<Trajectory> truth;
    for (const auto& t : truth_) truth.push_back(t.poses);
    const auto lt = eval::evaluateLoops(r->keyframes, r->loops, truth);
    const auto kept =
        eval::scoreLoops(r->loops, lt, [](const graph::Loop& l) { return l.accepted; });
    QVERIFY2(kept.total >= 6, qPrintable(QString::number(kept.total)));
    QCOMPARE(kept.true_loops, kept.total);  // precision 1 after RANSAC
    QVERIFY(!lt.overlapping_session_pairs.empty());
    for (const auto& [a, b] : lt.overlapping_session_pairs)
      QCOMPARE(r->graph.scene_of_session[size_t(a)], r->graph.scene_of_session[size_t(b)]);
    QCOMPARE(r->graph.scenes.size(), size_t(1));
    QCOMPARE(r->graph.scenes[0].root, 0);  // smallest id
    // Every rejected loop says why.
    for (const auto& l : r->loops)
      if (!l.accepted) QVERIFY(!l.reason.empty());

    // The root-frame initialisation: the rigid BFS placement leaves the odometry's drift
    // between the sessions where they meet; the loop-only pose graph closes it.
    std::vector<Trajectory> rigid, refined;
    for (size_t s = 0; s < sessions_.size(); ++s)
      rigid.push_back(r->rigidRootPoses(sessions_[s], int(s))),
          refined.push_back(r->rootPoses(sessions_[s], int(s)));
    const double offset_rigid =
        eval::offsetWhereSessionsMeet(rigid, truth, 0, r->keyframes, r->loops, lt);
    const double offset_refined =
        eval::offsetWhereSessionsMeet(refined, truth, 0, r->keyframes, r->loops, lt);
    const double ate_rigid = eval::interSessionAte(rigid, truth, 0);
    const double ate_refined = eval::interSessionAte(refined, truth, 0);
    qInfo(
        "offset where the sessions meet: rigid %.3f m, refined %.3f m; inter-session ATE %.2f "
        "-> %.2f m",
        offset_rigid, offset_refined, ate_rigid, ate_refined);
    QVERIFY2(offset_refined < 0.3, qPrintable(QString::number(offset_refined)));
    QVERIFY(offset_refined < 0.5 * offset_rigid);
    QVERIFY(ate_refined < ate_rigid);
    QCOMPARE(r->root_frame.scenes_refined, size_t(1));
    // The root session's first keyframe holds the root frame where it was.
    const size_t first = r->keyframes.by_session[0].front();
    QVERIFY(
        r->graph.T_root_keyframe[first].isApprox(r->keyframes.keyframes[first].T_odom_body, 1e-9));
  }

  void fullRunMeetsTheTruth() {
    ProgressSink progress;
    auto r = pipeline::runPipeline(sessions_, {}, progress);
    QVERIFY2(r.has_value(), r ? "" : r.error().describe().c_str());
    QCOMPARE(int(r->reached), int(pipeline::Stage::Fine));
    QVERIFY(r->scenes.size() == 1 && r->scenes[0].georeferenced);
    for (size_t s = 0; s < sessions_.size(); ++s) {
      QVERIFY(r->rtk[s].ok);
      const double err = std::abs(r->rtk[s].offset_s - truth_[s].rtk_time_offset_s);
      QVERIFY2(err < 0.025, qPrintable(QString("%1: %2 ms").arg(s).arg(err * 1000)));
      // A certain offset is the one the map uses: the coarse graph corrects uncertain ones only.
      QVERIFY(!r->rtk[s].offset_uncertain);
      QVERIFY(!r->clock_corrections_by_coarse.count(int(s)));
      QCOMPARE(r->finalClockOffset(int(s)), r->rtk[s].offset_s);
    }
    const auto truth = truthIn(r->origin);
    const auto raw = eval::trajectoryError(r->initial_poses, truth);
    const auto coarse = eval::trajectoryError(r->coarse_poses, truth);
    const auto fine = eval::trajectoryError(r->poses, truth);
    qInfo("ATE raw %.3f m, coarse %.3f m, fine %.3f m", raw.ate_m, coarse.ate_m, fine.ate_m);
    // Measured 0.031 m (RTK factors weighted by their correlated errors, none in dropouts).
    QVERIFY2(coarse.ate_m < 0.06, qPrintable(QString::number(coarse.ate_m)));
    QVERIFY(coarse.ate_m < 0.5 * raw.ate_m);
    QVERIFY2(fine.ate_m < coarse.ate_m + 0.01,
             qPrintable(QString("%1 %2").arg(fine.ate_m).arg(coarse.ate_m)));
    const auto& c = r->scenes[0].coarse;
    QVERIFY(c.ok && c.cost_after < c.cost_before);

    // Outputs: poses, report.json with its keys (the map is covered by the export tests).
    const std::string out = dir_.path().toStdString() + "/out";
    pipeline::OutputOptions oo;
    oo.write_map = false;
    QVERIFY(pipeline::writeRunOutputs(sessions_, *r, {}, oo, out).has_value());
    for (const auto& s : sessions_)
      QVERIFY(QFile::exists(QString::fromStdString(out + "/poses/" + s.info.name + ".txt")));
    std::ifstream in(out + "/report.json");
    const auto j = nlohmann::json::parse(in);
    for (const char* key :
         {"enu_origin", "crs", "sessions", "scenes", "loops", "timings_s", "peak_rss_mb"})
      QVERIFY2(j.contains(key), key);
    QCOMPARE(j["sessions"].size(), sessions_.size());
    QVERIFY(std::abs(j["sessions"][0]["time_offset_s"].get<double>() -
                     truth_[0].rtk_time_offset_s) < 0.025);
    const auto& first = j["sessions"][0];
    QVERIFY(first["time_offset_graph_correction_s"].is_null());
    QCOMPARE(first["time_offset_final_s"].get<double>(), first["time_offset_s"].get<double>());
    QCOMPARE(j["loops"][0]["T_a_b"].size(), size_t(16));
    // Every ICP-measured loop gives its translation σ, best to worst constrained direction.
    for (const auto& loop : j["loops"]) {
      if (!loop["verified"].get<bool>()) continue;
      const auto& sigma = loop["translation_sigma_m"];
      QCOMPARE(sigma.size(), size_t(3));
      QVERIFY(sigma[0].get<double>() > 0.0 && sigma[0] <= sigma[1] && sigma[1] <= sigma[2]);
    }
    QVERIFY(j["timings_s"].contains("coarse") && j["timings_s"].contains("fine"));
    checkStageTimings(j["stage_timings"], *r, sessions_);
    checkFigures(out + "/figures.json", j);
  }

  // figures.json: per session the MOGP series (thinned, σ per axis and the map's distance from
  // the RTK mean, which the coarse stage keeps within centimetres), per overlapping pair its
  // thinned height-difference raster, as many as report.json's overlap table lists.
  static void checkFigures(const std::string& path, const nlohmann::json& report) {
    std::ifstream in(path);
    QVERIFY2(in.good(), path.c_str());
    const auto f = nlohmann::json::parse(in);
    QCOMPARE(f["rtk"].size(), report["sessions"].size());
    for (const auto& series : f["rtk"]) {
      const auto& samples = series["samples"];
      QVERIFY(samples.size() > 100 && samples.size() <= 400);
      std::vector<double> residual;
      for (const auto& row : samples) {
        QCOMPARE(row.size(), size_t(7));
        for (int axis = 1; axis <= 3; ++axis) QVERIFY(row[size_t(axis)].get<double>() > 0.0);
        residual.push_back(row[4].get<double>());
      }
      std::nth_element(residual.begin(), residual.begin() + long(residual.size() / 2),
                       residual.end());
      QVERIFY2(residual[residual.size() / 2] < 0.15, series["session"].dump().c_str());
      QVERIFY(samples.front()[0].get<double>() < samples.back()[0].get<double>());
    }
    QCOMPARE(f["overlap_rasters"].size(), report["overlap_qa"].size());
    for (const auto& raster : f["overlap_rasters"]) {
      const int w = raster["width"], h = raster["height"];
      QVERIFY(w > 0 && h > 0 && std::max(w, h) <= 120);
      QCOMPARE(raster["dz_mm"].size(), size_t(w) * size_t(h));
    }
  }

  void withoutTimeAlignmentTheTrajectoryIsWorse() {
    pipeline::RunOptions with, without;
    with.until = without.until = pipeline::Stage::Coarse;
    without.time_alignment = false;
    without.nominal_clock_offset_s = sim::preset("small")->rtk.epoch_shift_s;
    auto a = pipeline::runPipeline(sessions_, with);
    without.precomputed_scene_graph = &a->scene_graph;
    auto b = pipeline::runPipeline(sessions_, without);
    QVERIFY(a && b);
    const auto truth = truthIn(a->origin);
    const double ate_with = eval::trajectoryError(a->poses, truth).ate_m;
    const double ate_without = eval::trajectoryError(b->poses, truth).ate_m;
    QVERIFY2(ate_without > 2.0 * ate_with,
             qPrintable(QString("%1 vs %2").arg(ate_without).arg(ate_with)));
  }

  void rejectingALoopChangesOnlyTheGraph() {
    auto r = graph::buildSceneGraph(sessions_);
    const auto it =
        std::find_if(r->loops.begin(), r->loops.end(), [](auto& l) { return l.accepted; });
    QVERIFY(it != r->loops.end());
    const graph::LoopOverride reject{it->session_a, it->session_b, it->time_a, it->time_b, false};
    graph::reresolveSceneGraph(*r, {1, 2, 3, 4}, {reject});
    const auto again = std::find_if(r->loops.begin(), r->loops.end(), [&](auto& l) {
      return l.session_a == reject.session_a && std::abs(l.time_a - reject.time_a) < 1e-6 &&
             std::abs(l.time_b - reject.time_b) < 1e-6;
    });
    QVERIFY(again != r->loops.end());
    QVERIFY(!again->accepted);
    QCOMPARE(QString::fromStdString(again->reason), QString("rejected by the user"));
    graph::reresolveSceneGraph(*r, {1, 2, 3, 4}, {});  // undo
    QVERIFY(again->accepted);
  }

  void aSessionThatOverlapsNothingIsItsOwnScene() {
    // A session of another scene (different seed: different terrain) joins three of ours.
    auto stranger = simulate("stranger", 77, 1);
    std::vector<io::Session> sessions(sessions_.begin(), sessions_.begin() + 3);
    stranger[0].info.name = "stranger";
    sessions.push_back(stranger[0]);
    for (size_t i = 0; i < sessions.size(); ++i) sessions[i].info.id = int(i) + 1;
    pipeline::RunOptions o;
    o.until = pipeline::Stage::Coarse;
    auto r = pipeline::runPipeline(sessions, o);
    QVERIFY2(r.has_value(), r ? "" : r.error().describe().c_str());
    QCOMPARE(r->scenes.size(), size_t(2));
    QCOMPARE(r->scenes[1].sessions, std::vector<int>{3});
    bool warned = false;
    for (const auto& w : r->warnings)
      warned = warned || w.find("stranger: overlaps no other") != std::string::npos;
    QVERIFY(warned);
  }

  void stagedRunStepsResetsAndTakesDecisions() {
    const auto sg = graph::buildSceneGraph(sessions_);
    QVERIFY(sg.has_value());
    pipeline::RunOptions o;
    o.precomputed_scene_graph = &*sg;
    pipeline::StagedRun run(sessions_, o);
    QVERIFY(run.runUntil(pipeline::Stage::Rtk).has_value());
    const double blurred = run.mapThickness(0.2);
    QVERIFY(run.runCoarse().has_value());
    const double coarse = run.mapThickness(0.2);
    QVERIFY2(coarse < blurred, qPrintable(QString("%1 vs %2").arg(coarse).arg(blurred)));
    // One fine step, then back to the coarse result, then to convergence.
    auto more = run.stepFine();
    QVERIFY(more.has_value());
    QCOMPARE(run.reached(), pipeline::Stage::Fine);
    QCOMPARE(run.result().scenes[0].fine.size(), size_t(1));
    const auto coarse_poses = run.result().coarse_poses;
    run.resetTo(pipeline::Stage::Coarse);
    QCOMPARE(run.reached(), pipeline::Stage::Coarse);
    QVERIFY(run.result().scenes[0].fine.empty());
    QVERIFY(run.result().poses[1][10].T_world_body.isApprox(coarse_poses[1][10].T_world_body));
    QVERIFY(run.runFine().has_value());
    QVERIFY(run.fineDone());
    QVERIFY(run.result().scenes[0].fine.size() >= 1);

    // The user adds a loop by hand between the keyframes of an accepted inter loop.
    const auto& loops = run.result().scene_graph.loops;
    const auto it = std::find_if(loops.begin(), loops.end(), [](const graph::Loop& l) {
      return l.accepted && l.kind == graph::LoopKind::Inter;
    });
    QVERIFY(it != loops.end());
    const graph::Loop chosen = *it;
    pipeline::ManualLoop manual;
    manual.session_a = chosen.session_a, manual.session_b = chosen.session_b;
    manual.time_a = chosen.time_a, manual.time_b = chosen.time_b;
    manual.guess_T_a_b = chosen.T_a_b_guess;
    QVERIFY(run.setLoopDecisions({}, {manual}).has_value());
    QCOMPARE(run.reached(), pipeline::Stage::SceneGraph);  // RTK onwards dropped
    const auto& after = run.result().scene_graph.loops;
    const auto added = std::find_if(after.begin(), after.end(), [](auto& l) { return l.manual; });
    QVERIFY(added != after.end());
    QVERIFY(added->accepted && added->forced);
    QVERIFY((added->T_a_b.translation() - chosen.T_a_b.translation()).norm() < 0.05);

    // A fixed session keeps its poses through the coarse stage.
    o.fixed_sessions = {1};
    run.setOptions(o, pipeline::Stage::Coarse);
    QVERIFY(run.runUntil(pipeline::Stage::Coarse).has_value());
    const auto& r = run.result();
    for (size_t i = 0; i < r.poses[1].size(); i += 50)
      QVERIFY((r.poses[1][i].T_world_body.translation() -
               r.initial_poses[1][i].T_world_body.translation())
                  .norm() < 1e-6);
    QVERIFY((r.poses[0].back().T_world_body.translation() -
             r.initial_poses[0].back().T_world_body.translation())
                .norm() > 1e-3);
  }

  void cancellingStopsWithAClearError() {
    ProgressSink progress([&](double f, const std::string&) {
      if (f > 0.2) progress.cancel();
    });
    auto r = pipeline::runPipeline(sessions_, {}, progress);
    QVERIFY(!r.has_value());
    QCOMPARE(int(r.error().code), int(ErrorCode::Cancelled));
  }
};

QTEST_APPLESS_MAIN(TestRun)
#include "test_run.moc"
