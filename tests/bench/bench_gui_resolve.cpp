// How long the GUI takes to answer a loop decision on a survey-sized project: the main window
// runs every stage on the project, then the Loops panel's Reject button drops one accepted
// inter-session loop, and the time is measured from that click until the fine stage has
// converged again (re-resolve from the cached ICP results, RTK, coarse, fine, the preview).
// The scene graph's own timings must not change: no ICP is run again.
// Run (one line): UMF_RESOLVE_PROJECT=~/.cache/uav-mapfusion/bench-scale/x1/survey.umf.json
//   xvfb-run -a build/ci/tests/bench/bench_gui_resolve --benchmark_format=json
#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTableWidget>
#include <QtTest>
#include <memory>

#include "common/memory.h"
#include "ui/engine_controller.h"
#include "ui/loops_panel.h"
#include "ui/main_window.h"
#include "ui/optimisation_panel.h"
#include "ui/pipeline_controller.h"
#include "widgets/point_cloud_viewport.h"

namespace {

using umf::pipeline::Stage;
using umf::ui::MainWindow;

constexpr qint64 kTimeoutMs = 3'600'000;

// Serves the GUI until `done` holds or the time runs out; false on a timeout.
template <class Done>
bool waitFor(Done done) {
  QElapsedTimer clock;
  clock.start();
  while (!done()) {
    if (clock.elapsed() > kTimeoutMs) return false;
    QTest::qWait(20);
  }
  return true;
}

bool fineConverged(const MainWindow& w) {
  const auto snap = w.pipeline()->snapshot();
  return snap && !w.engine()->busy() && snap->reached == Stage::Fine && snap->fine_done;
}

QPushButton* optimisationButton(MainWindow& w, const char* name) {
  return w.optimisationPanel()->findChild<QPushButton*>(QString::fromLatin1(name));
}

// The scene graph's ICP verification time in the snapshot's timings (0 when absent).
double icpSeconds(const MainWindow& w) {
  for (const auto& t : w.pipeline()->snapshot()->stage_timings)
    if (t.name == "scene_graph/icp_verification") return t.wall_s;
  return 0.0;
}

void BM_RejectLoopResolves(benchmark::State& state) {
  const QString project = qEnvironmentVariable("UMF_RESOLVE_PROJECT");
  if (project.isEmpty() || !QFile::exists(project)) {
    state.SkipWithError(
        "UMF_RESOLVE_PROJECT is not set to a project file (scripts/bench-scale.sh makes the "
        "survey-size projects)");
    return;
  }
  MainWindow w;
  w.resize(1600, 1000);
  w.show();
  w.openProject(project);
  if (!waitFor([&] { return w.workspace() != nullptr && !w.engine()->busy(); })) {
    state.SkipWithError("the project did not open");
    return;
  }
  QElapsedTimer first_run;
  first_run.start();
  QTest::mouseClick(optimisationButton(w, "runFine"), Qt::LeftButton);
  if (!waitFor([&] { return fineConverged(w); })) {
    state.SkipWithError("the first run did not reach a converged fine stage");
    return;
  }
  const double first_run_s = double(first_run.elapsed()) / 1000.0;
  const double icp_before = icpSeconds(w);
  auto* loops = w.loopsPanel();
  loops->setFilter(1, QString());  // accepted only
  const auto before = w.pipeline()->snapshot();
  int row = -1;
  for (int r = 0; r < loops->visibleRows() && row < 0; ++r)
    if (before->loops[size_t(loops->loopAtRow(r))].kind == umf::graph::LoopKind::Inter) row = r;
  if (row < 0) {
    state.SkipWithError("no accepted inter-session loop to reject");
    return;
  }
  const umf::graph::Loop chosen = before->loops[size_t(loops->loopAtRow(row))];
  const auto rejected = [&] {
    for (const auto& loop : w.pipeline()->snapshot()->loops)
      if (loop.time_a == chosen.time_a && loop.time_b == chosen.time_b) return !loop.accepted;
    return false;
  };
  loops->table()->selectRow(row);
  for (auto _ : state) {
    QElapsedTimer clock;
    clock.start();
    QTest::mouseClick(loops->findChild<QPushButton*>(QStringLiteral("rejectLoop")), Qt::LeftButton);
    // The decision first re-resolves the scene graph, then the downstream stages run again.
    if (!waitFor(rejected) || !waitFor([&] { return fineConverged(w); })) {
      state.SkipWithError("the re-solve did not converge");
      return;
    }
    state.SetIterationTime(double(clock.elapsed()) / 1000.0);
  }
  const auto after = w.pipeline()->snapshot();
  state.counters["first_run_s"] = first_run_s;
  state.counters["keyframes"] = double(after->keyframes.size());
  state.counters["loops_accepted_before"] = double(before->metrics.loops_accepted);
  state.counters["loops_accepted_after"] = double(after->metrics.loops_accepted);
  // Equal when the decision re-ran no ICP (the timings are those of the first scene graph).
  state.counters["icp_s_before"] = icp_before;
  state.counters["icp_s_after"] = icpSeconds(w);
}

BENCHMARK(BM_RejectLoopResolves)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  umf::keepFreedMemoryForReuse();  // as the application does
  umf::widgets::setDefaultSurfaceFormatForVtk();
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);  // settings of its own, no dialogs
  QCoreApplication::setOrganizationName(QStringLiteral("UAV-MapFusion-Bench"));
  QCoreApplication::setApplicationName(QStringLiteral("bench_gui_resolve"));
  QSettings().clear();
  qputenv("UMF_NO_DIALOGS", "1");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
