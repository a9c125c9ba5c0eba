#include <QtTest>
#include <functional>
#include <map>
#include <sstream>

#include "pipeline/parameters.h"

using namespace umf;

class TestParameters : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void projectValuesReachTheRunOptions() {
    project::Parameters p;
    p["scene_graph"]["keyframe_distance_m"] = 15.0;
    p["fine"]["max_iterations"] = 3.0;
    p["rtk"]["time_alignment"] = false;
    pipeline::RunOptions o;
    QVERIFY(pipeline::applyParameters(p, o).has_value());
    QCOMPARE(o.scene_graph.keyframes.translation_m, 15.0);
    QCOMPARE(o.fine.max_iterations, 3);
    QCOMPARE(o.time_alignment, false);
    const auto* spec = pipeline::findParameter("fine", "max_iterations");
    QVERIFY(spec);
    QCOMPARE(pipeline::parameterValue(*spec, o), 3.0);
    QCOMPARE(spec->stage, pipeline::Stage::Fine);
  }

  void badValuesAreRejectedByName() {
    pipeline::RunOptions o;
    project::Parameters range;
    range["fine"]["planarity_start_m"] = 5.0;
    auto r = pipeline::applyParameters(range, o);
    QVERIFY(!r);
    QVERIFY(r.error().message.find("fine.planarity_start_m") != std::string::npos);
    project::Parameters unknown;
    unknown["coarse"]["warp_factor"] = 1.0;
    r = pipeline::applyParameters(unknown, o);
    QVERIFY(!r && r.error().message.find("coarse.warp_factor") != std::string::npos);
    const auto* spec = pipeline::findParameter("fine", "max_iterations");
    QVERIFY(!pipeline::checkParameter(*spec, 2.5).empty());
    QVERIFY(pipeline::checkParameter(*spec, 4).empty());
    QVERIFY(!pipeline::checkParameter(*spec, std::nan("")).empty());
  }

  void everySpecReadsAndWritesItsField() {
    for (const auto& spec : pipeline::parameterSpecs()) {
      pipeline::RunOptions o;
      const double v = spec.flag      ? 1.0 - pipeline::parameterValue(spec, o)
                       : spec.integer ? spec.max
                                      : 0.5 * (spec.min + spec.max);
      project::Parameters p;
      if (spec.flag)
        p[spec.group][spec.name] = v != 0.0;
      else
        p[spec.group][spec.name] = v;
      QVERIFY2(pipeline::applyParameters(p, o).has_value(), spec.name.c_str());
      QCOMPARE(pipeline::parameterValue(spec, o), v);
    }
  }

  // A second path to every field: this table, written by hand, sets the field the spec's name
  // says; the registry must then read that value back through its own accessor, and no other
  // spec may see the change (two specs bound to one field, or a spec bound to the wrong one,
  // fail here). A new spec must be added to the table.
  void everySpecIsBoundToTheFieldItsNameSays() {
    using pipeline::RunOptions;
    const std::map<std::string, std::function<void(RunOptions&, double)>> fields = {
        {"scene_graph.keyframe_distance_m",
         [](RunOptions& o, double v) { o.scene_graph.keyframes.translation_m = v; }},
        {"scene_graph.keyframe_rotation_deg",
         [](RunOptions& o, double v) { o.scene_graph.keyframes.rotation_deg = v; }},
        {"scene_graph.icp_min_fitness",
         [](RunOptions& o, double v) { o.scene_graph.loops.icp.min_fitness = v; }},
        {"scene_graph.icp_max_rmse_m",
         [](RunOptions& o, double v) { o.scene_graph.loops.icp.max_rmse_m = v; }},
        {"scene_graph.rtk_gate",
         [](RunOptions& o, double v) { o.scene_graph.graph.rtk_gate = v != 0.0; }},
        {"scene_graph.rtk_proposals",
         [](RunOptions& o, double v) { o.scene_graph.proposals.enabled = v != 0.0; }},
        {"scene_graph.refine_root_frame",
         [](RunOptions& o, double v) { o.scene_graph.graph.refine_root_frame = v != 0.0; }},
        {"scene_graph.loop_max_tilt_deg",
         [](RunOptions& o, double v) { o.scene_graph.loops.max_tilt_deg = v; }},
        {"scene_graph.ransac_tolerance_m",
         [](RunOptions& o, double v) { o.scene_graph.graph.ransac_tolerance_m = v; }},
        {"rtk.speed_threshold_mps",
         [](RunOptions& o, double v) { o.rtk.window.speed_threshold_mps = v; }},
        {"rtk.window_s", [](RunOptions& o, double v) { o.rtk.window.window_s = v; }},
        {"rtk.dtw_window_s", [](RunOptions& o, double v) { o.rtk.dtw_window_s = v; }},
        {"rtk.refined_offset_sigma_s",
         [](RunOptions& o, double v) { o.rtk.refined_offset_sigma_s = v; }},
        {"rtk.pooled_refinement",
         [](RunOptions& o, double v) { o.rtk.clock.pooled_refinement = v != 0.0; }},
        {"rtk.max_offset_sigma_s",
         [](RunOptions& o, double v) { o.rtk.clock.max_offset_sigma_s = v; }},
        {"rtk.max_along_track_sigma_m",
         [](RunOptions& o, double v) { o.rtk.clock.max_along_track_sigma_m = v; }},
        {"rtk.time_alignment", [](RunOptions& o, double v) { o.time_alignment = v != 0.0; }},
        {"rtk.use_rtk", [](RunOptions& o, double v) { o.use_rtk = v != 0.0; }},
        {"coarse.loop_cauchy", [](RunOptions& o, double v) { o.coarse.loop_cauchy = v; }},
        {"coarse.rtk_huber", [](RunOptions& o, double v) { o.coarse.rtk_huber = v; }},
        {"coarse.odometry_gravity_aligned",
         [](RunOptions& o, double v) { o.coarse.odometry.gravity_aligned = v != 0.0; }},
        {"coarse.odometry_sigma_tilt_rad",
         [](RunOptions& o, double v) { o.coarse.odometry.sigma_tilt_rad = v; }},
        {"coarse.odometry_sigma_gravity_rad",
         [](RunOptions& o, double v) { o.coarse.odometry.sigma_gravity_rad = v; }},
        {"coarse.rtk_fixed_correlation_s",
         [](RunOptions& o, double v) { o.coarse.rtk_fixed_correlation_s = v; }},
        {"coarse.rtk_wander_correlation_s",
         [](RunOptions& o, double v) { o.coarse.rtk_wander_correlation_s = v; }},
        {"coarse.max_unheld_error_m", [](RunOptions& o, double v) { o.max_unheld_error_m = v; }},
        {"fine.plane_factor_per_cluster",
         [](RunOptions& o, double v) { o.fine.per_cluster = v != 0.0; }},
        {"fine.planarity_start_m", [](RunOptions& o, double v) { o.fine.planarity_start_m = v; }},
        {"fine.planarity_end_m", [](RunOptions& o, double v) { o.fine.planarity_end_m = v; }},
        {"fine.rtk_fixed_correlation_s",
         [](RunOptions& o, double v) { o.fine.rtk_fixed_correlation_s = v; }},
        {"fine.thicker_tolerance", [](RunOptions& o, double v) { o.fine.thicker_tolerance = v; }},
        {"fine.root_voxel_m", [](RunOptions& o, double v) { o.fine.root_voxel_m = v; }},
        {"fine.backtrack_steps", [](RunOptions& o, double v) { o.fine.backtrack_steps = int(v); }},
        {"fine.max_iterations", [](RunOptions& o, double v) { o.fine.max_iterations = int(v); }},
        {"scene_graph.min_pair_loops",
         [](RunOptions& o, double v) { o.scene_graph.graph.min_pair_loops = int(v); }},
        {"scene_graph.keypoint_min_bins",
         [](RunOptions& o, double v) { o.scene_graph.btc.summary_min = int(v); }},
        {"scene_graph.retrieval_neighbours",
         [](RunOptions& o, double v) { o.scene_graph.btc.neighbours_per_triangle = int(v); }},
        {"scene_graph.query_triangles",
         [](RunOptions& o, double v) { o.scene_graph.btc.query_triangles = int(v); }},
    };
    const RunOptions defaults;
    for (const auto& spec : pipeline::parameterSpecs()) {
      const std::string key = spec.group + "." + spec.name;
      const auto it = fields.find(key);
      QVERIFY2(it != fields.end(), qPrintable("no second path for " + QString::fromStdString(key)));
      const double standard = pipeline::parameterValue(spec, defaults);
      const double v = spec.flag ? 1.0 - standard : standard == spec.max ? spec.min : spec.max;
      RunOptions o;
      it->second(o, v);
      QVERIFY2(pipeline::parameterValue(spec, o) == v, key.c_str());
      for (const auto& other : pipeline::parameterSpecs())
        if (&other != &spec)
          QVERIFY2(pipeline::parameterValue(other, o) == pipeline::parameterValue(other, defaults),
                   qPrintable(QString::fromStdString(key + " also moved " + other.group + "." +
                                                     other.name)));
    }
    QCOMPARE(fields.size(), pipeline::parameterSpecs().size());
  }

  // A help text that quotes a default quotes the default in force (computed, not written
  // twice), and every placeholder of its template is filled.
  void helpTextsQuoteTheDefaults() {
    const auto* gate = pipeline::findParameter("scene_graph", "rtk_gate");
    QVERIFY(gate);
    const pipeline::RunOptions d;
    std::ostringstream metres;
    metres << d.scene_graph.graph.rtk_gate_m;
    const std::string quoted = "within " + metres.str();
    QVERIFY2(gate->help.find(quoted) != std::string::npos, gate->help.c_str());
    QCOMPARE(gate->help_args.size(), size_t(2));
    for (const auto& spec : pipeline::parameterSpecs()) {
      QVERIFY2(!spec.help.empty() && !spec.help_template.empty(), spec.name.c_str());
      for (size_t k = 1; k <= 9; ++k) {
        const std::string placeholder = {'%', char('0' + k)};
        QVERIFY2(spec.help.find(placeholder) == std::string::npos, spec.help.c_str());
        QCOMPARE(spec.help_template.find(placeholder) != std::string::npos,
                 k <= spec.help_args.size());
      }
    }
  }

  void loopDecisionsBecomeOverridesByIndex() {
    project::Project project;
    project.loop_decisions.push_back({7, 3, 10.0, 20.0, project::LoopVerdict::Reject, {}, {}});
    project.loop_decisions.push_back({3, 9, 1.0, 2.0, project::LoopVerdict::Accept, {}, {}});
    std::vector<io::Session> sessions(2);
    sessions[0].info.id = 3, sessions[1].info.id = 7;
    const auto overrides = pipeline::loopOverrides(project, sessions);
    QCOMPARE(overrides.size(), size_t(1));  // session 9 is not open
    QCOMPARE(overrides[0].session_a, 1);
    QCOMPARE(overrides[0].session_b, 0);
    QCOMPARE(overrides[0].accept, false);
  }
};

QTEST_APPLESS_MAIN(TestParameters)
#include "test_parameters.moc"
