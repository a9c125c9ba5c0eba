// Viewport frame time for 1 M and 10 M points, rendered offscreen under Xvfb (llvmpipe here),
// for the full cloud and for the level-of-detail subset drawn while the camera moves.
// Run: xvfb-run -a build/release/tests/bench/bench_viewport --benchmark_format=json
#include <benchmark/benchmark.h>

#include <QApplication>
#include <random>

#include "widgets/point_cloud_viewport.h"

namespace {

umf::PointCloud randomTerrain(size_t n) {
  umf::PointCloud cloud;
  cloud.points.resize(n);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> xy(-500.f, 500.f);
  for (auto& p : cloud.points) {
    p.x() = xy(rng), p.y() = xy(rng);
    p.z() = 10.f * std::sin(p.x() / 50.f) * std::cos(p.y() / 70.f);
  }
  return cloud;
}

void frameTime(benchmark::State& state, bool interacting) {
  const size_t n = size_t(state.range(0));
  umf::widgets::PointCloudViewport view;
  view.resize(800, 600);
  view.show();
  view.setInteractivePointBudget(1'000'000);
  view.setCloud(randomTerrain(n));
  view.setInteracting(interacting);
  view.grabFramebuffer();  // first frame uploads the buffers
  for (auto _ : state) {
    view.orbit(2.0, 0.0);
    view.grabFramebuffer();  // renders synchronously
    state.SetIterationTime(view.lastFrameMs() / 1000.0);
  }
  state.counters["points"] = double(n);
  state.counters["drawn_points"] = double(interacting ? view.lodPointCount() : n);
}

void BM_FrameFull(benchmark::State& state) {
  frameTime(state, false);
}
void BM_FrameInteracting(benchmark::State& state) {
  frameTime(state, true);
}

BENCHMARK(BM_FrameFull)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK(BM_FrameInteracting)
    ->Arg(1'000'000)
    ->Arg(10'000'000)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace

int main(int argc, char** argv) {
  umf::widgets::setDefaultSurfaceFormatForVtk();
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
