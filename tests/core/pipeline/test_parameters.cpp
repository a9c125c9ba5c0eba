#include <QtTest>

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
