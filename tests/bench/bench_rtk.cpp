// RTK stage kernels: local-GP predictions for 10 000 scan times (one core), hyper-parameter
// fitting, and DTW on long windows.
// Run: build/release/tests/bench/bench_rtk --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "rtk/dtw.h"
#include "rtk/local_gp.h"

namespace {

std::vector<umf::rtk::GpSample> survey(double seconds) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  std::vector<umf::rtk::GpSample> out;
  for (double t = 0; t < seconds; t += 0.2) {
    if (std::fmod(t, 300.0) > 200 && std::fmod(t, 300.0) < 208) continue;  // dropouts
    const Eigen::Vector3d p(10 * t, 80 * std::sin(t / 30), 120);
    out.push_back(
        {1.7e9 + t, p + Eigen::Vector3d(0.02 * n(rng), 0.02 * n(rng), 0.03 * n(rng)), 0.02, 0.03});
  }
  return out;
}

void BM_GpPredict10kScans(benchmark::State& state) {
  const auto samples = survey(1000.0);
  const umf::rtk::GpHyper hyper{1.5, 0.5, 1.0};
  std::vector<double> queries;
  for (int i = 0; i < 10000; ++i) queries.push_back(1.7e9 + i * 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(umf::rtk::predict(samples, hyper, queries));
  state.counters["queries"] = 10000;
}
BENCHMARK(BM_GpPredict10kScans)->Unit(benchmark::kMillisecond);

void BM_GpFit(benchmark::State& state) {
  const auto samples = survey(1000.0);
  for (auto _ : state) benchmark::DoNotOptimize(umf::rtk::fitHyperParameters(samples));
}
BENCHMARK(BM_GpFit)->Unit(benchmark::kMillisecond);

void BM_DtwBanded(benchmark::State& state) {
  const int m = int(state.range(0));
  std::vector<double> a(static_cast<size_t>(m)), b(static_cast<size_t>(m / 2));
  for (int i = 0; i < m; ++i) a[size_t(i)] = std::sqrt(double(i));
  for (int j = 0; j < m / 2; ++j) b[size_t(j)] = std::sqrt(2.0 * j);
  for (auto _ : state) benchmark::DoNotOptimize(umf::rtk::dtw(a, b));
}
BENCHMARK(BM_DtwBanded)->Arg(1000)->Arg(4000)->Arg(16000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
