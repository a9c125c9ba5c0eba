// The batch workflow's steps on the simulated `small` project: each runs once and is found in
// the cache after, a step whose inputs are missing is refused by name, a changed parameter
// invalidates only the steps it reaches (and only those become Slurm jobs), and the merged
// map and poses are those of `run`.
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "export/las.h"
#include "export/las_tiles.h"
#include "pipeline/run_outputs.h"
#include "pipeline/slurm_workflow.h"
#include "pipeline/workflow.h"
#include "support/small_project.h"

using namespace umf;
using namespace umf::pipeline;

namespace {

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The points as a sorted list of (session, millimetre coordinates): order-free comparison.
std::vector<std::array<int64_t, 4>> pointSet(const exporter::LasData& las) {
  std::vector<std::array<int64_t, 4>> set;
  for (const auto& p : las.points)
    set.push_back({p.source_id, std::llround(p.xyz.x() * 1000), std::llround(p.xyz.y() * 1000),
                   std::llround(p.xyz.z() * 1000)});
  std::sort(set.begin(), set.end());
  return set;
}

}  // namespace

class TestWorkflowSteps : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::string project_, cache_, out_;

 private Q_SLOTS:
  void initTestCase() {
    std::string error;
    project_ = test::makeSmallProject(dir_.path(), error).toStdString();
    QVERIFY2(!project_.empty(), error.c_str());
    cache_ = dir_.filePath(QStringLiteral("cache")).toStdString();
    out_ = dir_.filePath(QStringLiteral("batch")).toStdString();
  }

  void eachStepRunsOnceAndTheMergeIsTheRunsMap() {
    auto run = loadProjectRun(project_, cache_);
    QVERIFY2(run.has_value(), run ? "" : run.error().describe().c_str());
    WorkflowSettings settings;
    settings.loop_parts = 3, settings.export_parts = 3, settings.tile_cell_m = 40.0;
    auto steps = workflowSteps(*run, settings, out_);
    QCOMPARE(steps.size(), run->sessions.size() + 3 + 1 + 3 + 1);
    for (const auto& s : steps) QVERIFY(!s.done);
    // A step before the ones it reads: refused, naming what is missing.
    const auto* slice = stepsOf(steps, StepKind::VerifyLoops).front();
    auto early = runWorkflowStep(*run, settings, out_, *slice);
    QVERIFY(!early.has_value());
    QVERIFY2(early.error().describe().find("prepare step 0") != std::string::npos,
             early.error().describe().c_str());
    const auto* solve = stepsOf(steps, StepKind::Solve).front();
    for (const auto* prepare : stepsOf(steps, StepKind::Prepare))
      QVERIFY(runWorkflowStep(*run, settings, out_, *prepare).has_value());
    early = runWorkflowStep(*run, settings, out_, *solve);
    QVERIFY(!early.has_value());
    QVERIFY2(early.error().describe().find("verify-loops step 0") != std::string::npos,
             early.error().describe().c_str());
    steps = workflowSteps(*run, settings, out_);
    for (const auto& s : steps) {
      auto outcome = runWorkflowStep(*run, settings, out_, s);
      QVERIFY2(outcome.has_value(), outcome ? "" : outcome.error().describe().c_str());
      QCOMPARE(outcome->skipped, s.kind == StepKind::Prepare);
    }
    steps = workflowSteps(*run, settings, out_);
    for (const auto& s : steps) QVERIFY2(s.done, stepName(s.kind));
    auto again = runWorkflowStep(*run, settings, out_, *stepsOf(steps, StepKind::Solve).front());
    QVERIFY(again.has_value() && again->skipped);

    // The same project through `run` (after the steps, so both read the same RTK cache), its
    // scene graph computed here, not taken from the workflow's cache.
    RunOptions independent = run->options;
    independent.reuse_workflow_scene_graph = false;
    auto result = runPipeline(run->sessions, independent);
    QVERIFY(result.has_value());
    auto timed = [](const RunResult& r, const char* name) {
      return std::any_of(r.stage_timings.begin(), r.stage_timings.end(),
                         [&](const StageTiming& t) { return t.name == name; });
    };
    QVERIFY(!timed(*result, "scene_graph/from_workflow_cache"));
    // `run` and the GUI on the same project take the workflow's scene graph: the same poses.
    auto handed_over = runPipeline(run->sessions, run->options);
    QVERIFY(handed_over.has_value());
    QVERIFY(timed(*handed_over, "scene_graph/from_workflow_cache"));
    QVERIFY(!timed(*handed_over, "scene_graph/keyframe_pass"));
    QCOMPARE(handed_over->scene_graph.loops.size(), result->scene_graph.loops.size());
    for (size_t s = 0; s < result->poses.size(); ++s)
      for (size_t k = 0; k < result->poses[s].size(); ++k)
        QVERIFY(handed_over->poses[s][k].T_world_body.matrix() ==
                result->poses[s][k].T_world_body.matrix());
    QVERIFY(result->scene_graph.stats.icp_verified > 10);
    const std::string report =
        fileText(stepsOf(steps, StepKind::Solve).front()->output + "/report.json");
    QVERIFY2(
        report.find("\"icp_verified\": " +
                    std::to_string(result->scene_graph.stats.icp_verified)) != std::string::npos,
        report.substr(0, 2000).c_str());
    OutputOptions output;
    const std::string direct = dir_.filePath(QStringLiteral("direct")).toStdString();
    QVERIFY(writeRunOutputs(run->sessions, *result, run->options, output, direct).has_value());
    for (const auto& s : run->sessions) {
      const std::string name = "/poses/" + io::safeFileName(s.info.name) + ".txt";
      QVERIFY(!fileText(direct + name).empty());
      QCOMPARE(fileText(out_ + name), fileText(direct + name));
    }
    auto merged = exporter::readLas(out_ + "/map.las");
    auto single = exporter::readLas(direct + "/map.las");
    QVERIFY(merged.has_value() && single.has_value());
    QVERIFY(merged->points.size() > 10000);
    QCOMPARE(merged->header.point_count, single->header.point_count);
    QVERIFY(merged->header.min == single->header.min);
    QVERIFY(merged->header.max == single->header.max);
    QVERIFY(pointSet(*merged) == pointSet(*single));
    // Every part holds a share of the map (the grid spreads the cells).
    for (const auto* part : stepsOf(steps, StepKind::Export)) {
      auto las = exporter::readLas(part->output + "/map_scene0.las");
      QVERIFY(las.has_value());
      QVERIFY2(las->points.size() > merged->points.size() / 10,
               qPrintable(QString::number(las->points.size())));
    }
  }

  // The same parts merged as a tile set: a new merge step only, and the tiles together hold the
  // map's points, session by session.
  void aTileSetHoldsTheSameMap() {
    auto run = loadProjectRun(project_, cache_);
    QVERIFY(run.has_value());
    WorkflowSettings settings;
    settings.loop_parts = 3, settings.export_parts = 3, settings.tile_cell_m = 40.0;
    settings.tile_set_m = 60.0;
    const std::string tiled = dir_.filePath(QStringLiteral("tiled")).toStdString();
    const auto steps = workflowSteps(*run, settings, tiled);
    for (const auto& s : steps) QCOMPARE(s.done, s.kind != StepKind::Merge);
    auto merged = runWorkflowStep(*run, settings, tiled, *stepsOf(steps, StepKind::Merge).front());
    QVERIFY2(merged.has_value(), merged ? "" : merged.error().describe().c_str());
    auto index = exporter::readLasTileIndex(tiled + "/map_tiles");
    QVERIFY2(index.has_value(), index ? "" : index.error().describe().c_str());
    auto single = exporter::readLas(out_ + "/map.las");
    QVERIFY(single.has_value());
    QCOMPARE(index->points, single->header.point_count);
    QVERIFY(index->tiles.size() > 4);
    std::map<uint16_t, uint64_t> tiles_per_source, map_per_source;
    for (const auto& t : index->tiles)
      for (const auto& [id, n] : t.points_per_source) tiles_per_source[id] += n;
    for (const auto& p : single->points) ++map_per_source[p.source_id];
    QCOMPARE(tiles_per_source, map_per_source);
    QVERIFY(!QFile::exists(QString::fromStdString(tiled + "/map.las")));
  }

  // A fine-stage parameter: the per-session RTK alignment stays, the solve and what follows
  // are new; a lost map part is missing again and the others stay done.
  void aChangeReachesOnlyTheStepsThatDependOnIt() {
    auto run = loadProjectRun(project_, cache_);
    QVERIFY(run.has_value());
    WorkflowSettings settings;
    settings.loop_parts = 3, settings.export_parts = 3, settings.tile_cell_m = 40.0;
    const auto before = workflowSteps(*run, settings, out_);
    std::filesystem::remove_all(stepsOf(before, StepKind::Export)[1]->output);
    auto lost = workflowSteps(*run, settings, out_);
    QVERIFY(!stepsOf(lost, StepKind::Export)[1]->done);
    QVERIFY(stepsOf(lost, StepKind::Export)[0]->done && stepsOf(lost, StepKind::Solve)[0]->done);
    // The delivered map is still there: the workflow is complete, nothing is submitted.
    QVERIFY(stepsOf(lost, StepKind::Merge)[0]->done);
    SlurmSettings slurm;
    slurm.cli = "/usr/bin/uav-mapfusion-cli";
    QVERIFY(slurmJobs(*run, lost, slurm, out_ + "/workflow").empty());

    auto project = project::loadProject(project_);
    QVERIFY(project.has_value());
    project->parameters["fine"]["max_iterations"] = 2.0;
    QVERIFY(project::saveProject(*project, project_).has_value());
    auto changed = loadProjectRun(project_, cache_);
    QVERIFY(changed.has_value());
    const auto after = workflowSteps(*changed, settings, out_);
    for (size_t k = 0; k < run->sessions.size() + 3; ++k) {  // prepare and verify-loops
      QCOMPARE(after[k].key, before[k].key);
      QVERIFY(after[k].done);
    }
    QVERIFY(stepsOf(after, StepKind::Solve)[0]->key != stepsOf(before, StepKind::Solve)[0]->key);
    for (const auto* s : stepsOf(after, StepKind::Export)) QVERIFY(!s->done);
    QVERIFY(!stepsOf(after, StepKind::Merge)[0]->done);
    // As Slurm jobs: the solve, the three parts as one array, the merge, chained by afterok.
    const auto jobs = slurmJobs(*changed, after, slurm, out_ + "/workflow");
    QCOMPARE(jobs.size(), size_t(3));
    QCOMPARE(jobs[0].kind, StepKind::Solve);
    QCOMPARE(jobs[1].indices, (std::vector<int>{1, 2, 3}));
    QVERIFY2(jobs[1].script.find("#SBATCH --array=1,2,3\n") != std::string::npos,
             jobs[1].script.c_str());
    QVERIFY(jobs[1].script.find("export '" + project_ + "' --tile \"$SLURM_ARRAY_TASK_ID/3\"") !=
            std::string::npos);
    auto submit = writeSlurmWorkflow(jobs, out_ + "/workflow");
    QVERIFY(submit.has_value());
    const std::string text = fileText(*submit);
    QVERIFY2(text.find("--dependency=afterok:$after") != std::string::npos, text.c_str());
    QVERIFY(text.find("solve.sbatch") < text.find("export.sbatch"));
    QVERIFY(text.find("export.sbatch") < text.find("merge.sbatch"));
    QVERIFY(text.find("prepare.sbatch") == std::string::npos);

    // An ICP gate: the keyframes stay, the loop slices and all after them are new.
    project->parameters["scene_graph"]["icp_max_rmse_m"] = 0.2;
    QVERIFY(project::saveProject(*project, project_).has_value());
    auto icp = loadProjectRun(project_, cache_);
    QVERIFY(icp.has_value());
    const auto icp_steps = workflowSteps(*icp, settings, out_);
    for (const auto* s : stepsOf(icp_steps, StepKind::Prepare)) QVERIFY(s->done);
    for (const auto* s : stepsOf(icp_steps, StepKind::VerifyLoops)) QVERIFY(!s->done);
    const auto icp_jobs = slurmJobs(*icp, icp_steps, slurm, out_ + "/workflow");
    QCOMPARE(icp_jobs.size(), size_t(4));
    QCOMPARE(icp_jobs[0].kind, StepKind::VerifyLoops);
    QVERIFY2(icp_jobs[0].script.find("verify-loops '" + project_ +
                                     "' --part \"$SLURM_ARRAY_TASK_ID/3\"") != std::string::npos,
             icp_jobs[0].script.c_str());
    // The keyframe spacing: every step is new, prepare as an array of the session ids.
    project->parameters["scene_graph"]["keyframe_distance_m"] = 12.0;
    QVERIFY(project::saveProject(*project, project_).has_value());
    auto spacing = loadProjectRun(project_, cache_);
    QVERIFY(spacing.has_value());
    const auto spacing_jobs =
        slurmJobs(*spacing, workflowSteps(*spacing, settings, out_), slurm, out_ + "/workflow");
    QCOMPARE(spacing_jobs.size(), size_t(5));
    QCOMPARE(spacing_jobs[0].kind, StepKind::Prepare);
    QCOMPARE(spacing_jobs[0].indices.size(), spacing->sessions.size());
  }
};

QTEST_APPLESS_MAIN(TestWorkflowSteps)
#include "test_workflow_steps.moc"
