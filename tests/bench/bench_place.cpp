// BTC retrieval time per query versus database size, on synthetic descriptors: keypoints
// uniform over a 150 m square with random heights and occupancy bits, so that the triangle
// sides fill the key space evenly and every database frame adds entries near every query
// triangle (the worst case for a hash table whose buckets grow with the database).
// Run: build/release/tests/bench/bench_place --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <random>

#include "place/btc.h"
#include "place/voxel_grid.h"

namespace {

umf::place::BtcDescriptor syntheticDescriptor(std::mt19937& rng) {
  std::uniform_real_distribution<float> xy(0.0f, 150.0f), z(0.0f, 15.0f);
  std::uniform_int_distribution<int> bin(0, 59);
  umf::place::BtcDescriptor d;
  for (int k = 0; k < 120; ++k) {
    umf::place::Keypoint kp;
    kp.position = {xy(rng), xy(rng), z(rng)};
    for (int b = 0; b < 12; ++b) kp.bits |= uint64_t(1) << bin(rng);
    kp.summary = std::popcount(kp.bits);
    d.keypoints.push_back(kp);
  }
  d.triangles = umf::place::btcTriangles(d.keypoints, {});
  return d;
}

void retrieval(benchmark::State& state, const umf::place::BtcConfig& config) {
  std::mt19937 rng(3);
  umf::place::BtcDatabase db(config);
  for (int f = 0; f < state.range(0); ++f) db.add(syntheticDescriptor(rng));
  std::vector<umf::place::BtcDescriptor> queries;
  for (int q = 0; q < 16; ++q) queries.push_back(syntheticDescriptor(rng));
  db.query(queries[0], [](size_t) { return true; });  // builds the index outside the timing
  size_t q = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(db.query(queries[q++ % queries.size()], [](size_t) { return true; }));
  state.counters["database_frames"] = double(state.range(0));
  state.counters["triangles_per_frame"] = double(queries[0].triangles.size());
}
// The default: the nearest 32 entries within the side tolerance per query triangle, in the
// sides + heights key.
void BM_BtcRetrieval(benchmark::State& state) {
  retrieval(state, {});
}
BENCHMARK(BM_BtcRetrieval)->RangeMultiplier(2)->Range(125, 4000)->Unit(benchmark::kMillisecond);

// For comparison, every entry within the side tolerance (what the public code's hash table
// visits): the work grows with the database.
void BM_BtcRetrievalExhaustive(benchmark::State& state) {
  umf::place::BtcConfig config;
  config.height_key_weight = 0.0;
  config.neighbours_per_triangle = 1 << 30;
  retrieval(state, config);
}
BENCHMARK(BM_BtcRetrievalExhaustive)
    ->RangeMultiplier(2)
    ->Range(125, 1000)
    ->Unit(benchmark::kMillisecond);

// Submap accumulation as the keyframe pass does it: each scan's points added to the voxel
// grids of the four submaps around it, about 10⁵ voxels each (a survey submap at 0.25 m).
// Points per second per submap add.
void BM_SubmapVoxelAdds(benchmark::State& state) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> xy(-60.0f, 60.0f), ground(-0.2f, 0.2f), wall(0.0f, 12.0f);
  std::bernoulli_distribution on_wall(0.2);
  std::vector<Eigen::Vector3f> scan(24'000);
  size_t added = 0;
  for (auto _ : state) {
    std::vector<umf::place::VoxelAccumulator> submaps;
    for (int k = 0; k < 4; ++k) submaps.emplace_back(0.25f);
    for (int s = 0; s < 20; ++s) {
      for (auto& p : scan) p = {xy(rng), xy(rng), on_wall(rng) ? wall(rng) : ground(rng)};
      for (auto& submap : submaps)
        for (const auto& p : scan) submap.add(p);
      added += 4 * scan.size();
    }
    benchmark::DoNotOptimize(submaps.front().voxels());
  }
  state.counters["adds_per_s"] = benchmark::Counter(double(added), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SubmapVoxelAdds)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
