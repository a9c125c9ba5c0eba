// BTC retrieval time per query versus database size, on synthetic descriptors: keypoints
// uniform over a 150 m square with random heights and occupancy bits, so that the triangle
// sides fill the key space evenly and every database frame adds entries near every query
// triangle (the worst case for a hash table whose buckets grow with the database).
// Run: build/release/tests/bench/bench_place --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <cmath>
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

// A submap merged from the sorted voxels of its segments of scans, as the keyframe pass builds
// it: eight segments whose footprints move along a 120 m wide strip, each overlapping the next
// by half, so that a voxel lies in about 1.5 of them (as on a survey), ~2.5·10⁵ voxels merged.
// Voxels merged per second.
void BM_SubmapMerge(benchmark::State& state) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> along(0.0f, 22.5f), across(0.0f, 120.0f),
      ground(-0.2f, 0.2f);
  std::vector<umf::place::SortedVoxels> segments;
  for (int part = 0; part < 8; ++part) {
    umf::place::VoxelAccumulator grid(0.25f);
    std::vector<Eigen::Vector3f> points(130'000);
    for (auto& p : points) p = {15.0f * float(part) + along(rng), across(rng), ground(rng)};
    grid.add(points);
    segments.push_back(grid.sorted());
  }
  std::vector<const umf::place::SortedVoxels*> parts;
  for (const auto& segment : segments) parts.push_back(&segment);
  size_t merged = 0;
  for (auto _ : state) {
    const auto centroids = umf::place::mergedCentroids(parts, Eigen::Vector3d(60.0, 60.0, 0.0));
    merged += centroids.size();
    benchmark::DoNotOptimize(centroids.data());
  }
  state.counters["voxels_per_s"] = benchmark::Counter(double(merged), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SubmapMerge)->Unit(benchmark::kMillisecond);

// A descriptor extracted from a submap like a survey's: ~2.5·10⁵ centroids of rolling ground
// with a few buildings standing on it. Keyframes per second.
void BM_BtcExtraction(benchmark::State& state) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> xy(-60.0f, 60.0f), unit(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> submap;
  for (int i = 0; i < 230'000; ++i) {
    const float x = xy(rng), y = xy(rng);
    submap.emplace_back(x, y, 2.0f * std::sin(0.05f * x) * std::cos(0.04f * y));
  }
  for (int b = 0; b < 12; ++b) {  // 12 buildings, 10 m square, 6 to 15 m tall: their walls
    const Eigen::Vector2f corner(xy(rng) * 0.8f, xy(rng) * 0.8f);
    const float height = 6.0f + 9.0f * unit(rng);
    for (int i = 0; i < 2'000; ++i) {
      const float s = 10.0f * unit(rng), z = height * unit(rng);
      const int wall = i % 4;
      const Eigen::Vector2f offset = wall == 0   ? Eigen::Vector2f(s, 0.0f)
                                     : wall == 1 ? Eigen::Vector2f(s, 10.0f)
                                     : wall == 2 ? Eigen::Vector2f(0.0f, s)
                                                 : Eigen::Vector2f(10.0f, s);
      submap.emplace_back(corner.x() + offset.x(), corner.y() + offset.y(), z);
    }
  }
  const umf::place::BtcConfig config;
  size_t triangles = 0;
  for (auto _ : state) {
    const auto descriptor = umf::place::extractBtc(submap, config);
    triangles = descriptor.triangles.size();
    benchmark::DoNotOptimize(descriptor.keypoints.data());
  }
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_BtcExtraction)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
