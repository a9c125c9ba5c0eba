#include "optim/fine.h"

#include <oneapi/tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "optim/factors.h"
#include "place/voxel_grid.h"

namespace umf::optim {
namespace {

constexpr int kChunk = 16;  // points per plane cost block

struct Moments {
  double n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  void add(const Eigen::Vector3d& p) { n += 1, sum += p, outer += p * p.transpose(); }
  void add(const Moments& m) { n += m.n, sum += m.sum, outer += m.outer; }
  Eigen::Vector3d mean() const { return sum / n; }
  // λ ascending, normal = eigenvector of the smallest.
  void eigen(Eigen::Vector3d& values, Eigen::Vector3d& normal) const {
    const Eigen::Vector3d mu = mean();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(outer / n - mu * mu.transpose());
    values = eig.eigenvalues().cwiseMax(0.0), normal = eig.eigenvectors().col(0);
  }
};

struct Leaf {
  Moments m;
  place::VoxelKey root = 0;
  Eigen::Vector3d centre, normal;
  double thickness = 0.0;
};

struct PlaneMap {
  std::vector<Leaf> leaves;
  std::vector<int> cluster_of_leaf;
  std::vector<Eigen::Vector3d> cluster_normal, cluster_centre;
  std::vector<double> cluster_thickness;
  // Per frame: (point index, leaf) of the points that fell in a plane leaf.
  std::vector<std::vector<std::pair<uint32_t, int>>> frame_leaf;
};

using PointRef = std::pair<uint32_t, uint32_t>;  // frame, point

// The leaves one root voxel splits into, with the (frame, point, leaf) of their points; leaf
// indices local to the root until the roots are merged in key order.
struct RootLeaves {
  std::vector<Leaf> leaves;
  std::vector<std::array<uint32_t, 3>> points;
};

struct Builder {
  const std::vector<std::vector<Eigen::Vector3d>>& world;
  const FineConfig& c;
  double planarity;

  void split(const std::vector<PointRef>& refs, const Eigen::Vector3d& lo, double size, int depth,
             place::VoxelKey root, RootLeaves& out) const {
    if (int(refs.size()) < c.min_points) return;
    Moments m;
    for (const auto& [f, i] : refs) m.add(world[f][i]);
    Eigen::Vector3d values, normal;
    m.eigen(values, normal);
    if (std::sqrt(values[0]) < planarity && values[1] > 4.0 * values[0]) {
      const auto leaf = uint32_t(out.leaves.size());
      out.leaves.push_back({m, root, m.mean(), normal, std::sqrt(values[0])});
      for (const auto& [f, i] : refs) out.points.push_back({f, i, leaf});
      return;
    }
    if (depth >= c.max_depth) return;
    const double half = size / 2;
    std::vector<PointRef> child[8];
    for (const auto& r : refs) {
      const Eigen::Vector3d& p = world[r.first][r.second];
      const int o = (p.x() >= lo.x() + half) | ((p.y() >= lo.y() + half) << 1) |
                    ((p.z() >= lo.z() + half) << 2);
      child[o].push_back(r);
    }
    for (int o = 0; o < 8; ++o)
      split(child[o], lo + half * Eigen::Vector3d(o & 1, (o >> 1) & 1, (o >> 2) & 1), half,
            depth + 1, root, out);
  }
};

int findRoot(std::vector<int>& parent, int i) {
  while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
  return i;
}

// Region growing: leaves in the same or neighbouring root voxels merge when coplanar and the
// merged cluster is still a plane at the iteration's threshold. Without that last test gently
// curved ground (farmland, valleys) grows into one "plane" metres off the local surface, and
// the plane factors bend the trajectories onto it (farmland +Fine AWD 0.1125 against the
// coarse 0.1021, ablation seed 5).
void growClusters(PlaneMap& map, const FineConfig& c, double planarity) {
  const int n = int(map.leaves.size());
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::unordered_map<place::VoxelKey, std::vector<int>> by_root;
  for (int i = 0; i < n; ++i) by_root[map.leaves[size_t(i)].root].push_back(i);
  std::vector<Moments> cluster(static_cast<size_t>(n));  // valid at union-find roots
  for (int i = 0; i < n; ++i) cluster[size_t(i)] = map.leaves[size_t(i)].m;
  const double planarity2 = planarity * planarity;
  const double cos_max = std::cos(c.merge_normal_deg * 3.14159265358979323846 / 180.0);
  auto unpack = [](place::VoxelKey k, int shift) { return int(int64_t((k >> shift) << 43) >> 43); };
  for (int i = 0; i < n; ++i) {
    const Leaf& a = map.leaves[size_t(i)];
    const int x = unpack(a.root, 42), y = unpack(a.root, 21), z = unpack(a.root, 0);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = by_root.find(place::voxelKey(x + dx, y + dy, z + dz));
          if (it == by_root.end()) continue;
          for (int j : it->second) {
            if (j <= i) continue;
            const Leaf& b = map.leaves[size_t(j)];
            if (std::abs(a.normal.dot(b.normal)) < cos_max) continue;
            if (std::abs(a.normal.dot(b.centre - a.centre)) > c.merge_distance_m ||
                std::abs(b.normal.dot(a.centre - b.centre)) > c.merge_distance_m)
              continue;
            const int ri = findRoot(parent, i), rj = findRoot(parent, j);
            if (ri == rj) continue;
            Moments merged = cluster[size_t(ri)];
            merged.add(cluster[size_t(rj)]);
            Eigen::Vector3d values, normal;
            merged.eigen(values, normal);
            if (values[0] >= planarity2) continue;  // the union would not be a plane
            parent[size_t(ri)] = rj, cluster[size_t(rj)] = merged;
          }
        }
  }
  std::unordered_map<int, int> index;
  std::vector<Moments> moments;
  map.cluster_of_leaf.assign(size_t(n), -1);
  for (int i = 0; i < n; ++i) {
    const int r = findRoot(parent, i);
    auto [it, inserted] = index.try_emplace(r, int(moments.size()));
    if (inserted) moments.emplace_back();
    moments[size_t(it->second)].add(map.leaves[size_t(i)].m);
    map.cluster_of_leaf[size_t(i)] = it->second;
  }
  for (const auto& m : moments) {
    Eigen::Vector3d values, normal;
    m.eigen(values, normal);
    map.cluster_normal.push_back(normal), map.cluster_centre.push_back(m.mean());
    map.cluster_thickness.push_back(std::sqrt(values[0]));
  }
}

std::vector<std::vector<Eigen::Vector3f>> thinnedFrames(const Problem& problem, int per_frame) {
  std::vector<std::vector<Eigen::Vector3f>> out(problem.frames.size());
  oneapi::tbb::parallel_for(size_t(0), problem.frames.size(), [&](size_t k) {
    const FramePoints& f = problem.frames[k];
    const size_t n = f.points ? f.points->size() : 0;
    const size_t step = std::max<size_t>(1, n / size_t(std::max(1, per_frame)));
    out[k].reserve((n + step - 1) / step);
    for (size_t i = 0; i < n; i += step) out[k].push_back(f.T_body_cloud * (*f.points)[i]);
  });
  return out;
}

struct BinnedPoint {
  place::VoxelKey root;
  uint32_t frame, point;
};

// Every point in W, and its root voxel: sorted, a root's points form one run in frame, point
// order, and the runs come in key order.
std::vector<BinnedPoint> binPoints(const std::vector<std::vector<Eigen::Vector3f>>& frames,
                                   const std::vector<Eigen::Isometry3d>& poses, const FineConfig& c,
                                   std::vector<std::vector<Eigen::Vector3d>>& world) {
  world.assign(frames.size(), {});
  std::vector<size_t> first(frames.size() + 1, 0);
  for (size_t f = 0; f < frames.size(); ++f) first[f + 1] = first[f] + frames[f].size();
  std::vector<BinnedPoint> binned(first.back());
  std::vector<uint64_t> roots(first.back());
  oneapi::tbb::parallel_for(size_t(0), frames.size(), [&](size_t f) {
    world[f].resize(frames[f].size());
    for (size_t i = 0; i < frames[f].size(); ++i) {
      const Eigen::Vector3d p = poses[f] * frames[f][i].cast<double>();
      world[f][i] = p;
      const size_t j = first[f] + i;
      roots[j] = place::voxelKey(place::voxelIndex(p.cast<float>(), float(c.root_voxel_m)));
      binned[j] = {roots[j], uint32_t(f), uint32_t(i)};
    }
  });
  // The points are in frame, point order already: a stable sort by root alone (a radix sort,
  // a few passes) gives the (root, frame, point) order.
  const std::vector<uint32_t> order = place::sortedOrder(roots);
  std::vector<BinnedPoint> sorted(order.size());
  oneapi::tbb::parallel_for(size_t(0), order.size(),
                            [&](size_t j) { sorted[j] = binned[order[j]]; });
  return sorted;
}

// Octree split of each root voxel into plane leaves, the roots on both cores; the leaves are
// numbered in key order, so the map does not depend on how the roots were shared out.
PlaneMap buildPlaneMap(const std::vector<std::vector<Eigen::Vector3f>>& frames,
                       const std::vector<Eigen::Isometry3d>& poses, double planarity,
                       const FineConfig& c, std::vector<std::vector<Eigen::Vector3d>>& world) {
  const std::vector<BinnedPoint> binned = binPoints(frames, poses, c, world);
  std::vector<size_t> run_start;
  for (size_t j = 0; j < binned.size(); ++j)
    if (j == 0 || binned[j].root != binned[j - 1].root) run_start.push_back(j);
  run_start.push_back(binned.size());
  const size_t runs = run_start.size() - 1;
  std::vector<RootLeaves> split(runs);
  const Builder builder{world, c, planarity};
  oneapi::tbb::parallel_for(size_t(0), runs, [&](size_t r) {
    std::vector<PointRef> refs;
    refs.reserve(run_start[r + 1] - run_start[r]);
    for (size_t j = run_start[r]; j < run_start[r + 1]; ++j)
      refs.push_back({binned[j].frame, binned[j].point});
    const Eigen::Vector3d& p = world[refs[0].first][refs[0].second];
    const Eigen::Vector3d lo = (p / c.root_voxel_m).array().floor() * c.root_voxel_m;
    builder.split(refs, lo, c.root_voxel_m, 0, binned[run_start[r]].root, split[r]);
  });
  PlaneMap map;
  map.frame_leaf.resize(frames.size());
  for (auto& root : split) {
    const int base = int(map.leaves.size());
    map.leaves.insert(map.leaves.end(), root.leaves.begin(), root.leaves.end());
    for (const auto& [f, i, leaf] : root.points) map.frame_leaf[f].push_back({i, base + int(leaf)});
    root = {};
  }
  growClusters(map, c, planarity);
  return map;
}

struct PlaneChunkCost {
  std::array<Eigen::Vector3d, kChunk> point, normal;
  std::array<double, kChunk> offset{}, weight{};  // residual = w (nᵀ(R p + t) − offset)

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(pose);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(pose + 4);
    for (int i = 0; i < kChunk; ++i) {
      const Eigen::Matrix<T, 3, 1> pw = q * point[size_t(i)].template cast<T>() + t;
      residual[i] = T(weight[size_t(i)]) *
                    (normal[size_t(i)].template cast<T>().dot(pw) - T(offset[size_t(i)]));
    }
    return true;
  }
};

struct PlanePoint {  // a frame's point (body frame) and the plane cluster it lies on
  Eigen::Vector3d p, n;
  double offset, h;
  int cluster;
};

struct FramePlanePoints {
  std::vector<PlanePoint> points;  ///< those that carry factors
  double sigma = 0.0, weight = 0.0;
};

// A frame's plane factors: points within `association_m` of their leaf's cluster, thinned to
// `factor_points_per_frame`, with the frame-level weight. Frames are independent: both cores.
std::vector<FramePlanePoints> framePlanePoints(
    const PlaneMap& map, const std::vector<std::vector<Eigen::Vector3f>>& frames,
    const std::vector<std::vector<Eigen::Vector3d>>& world, const FineConfig& c) {
  std::vector<FramePlanePoints> out(frames.size());
  oneapi::tbb::parallel_for(size_t(0), frames.size(), [&](size_t f) {
    std::vector<PlanePoint> assoc;
    for (const auto& [i, leaf] : map.frame_leaf[f]) {
      const int cl = map.cluster_of_leaf[size_t(leaf)];
      const Eigen::Vector3d& n = map.cluster_normal[size_t(cl)];
      const double offset = n.dot(map.cluster_centre[size_t(cl)]);
      if (std::abs(n.dot(world[f][i]) - offset) > c.association_m) continue;
      assoc.push_back(
          {frames[f][i].cast<double>(), n, offset, map.cluster_thickness[size_t(cl)], cl});
    }
    if (assoc.size() < 10) return;
    const size_t step = std::max<size_t>(1, assoc.size() / size_t(c.factor_points_per_frame));
    auto& used = out[f].points;
    for (size_t i = 0; i < assoc.size(); i += step) used.push_back(assoc[i]);
    double h2 = 0.0;
    for (const auto& a : used) h2 += a.h * a.h;
    const double sigma = std::max(c.sigma_floor_m, std::sqrt(h2 / double(used.size())));
    // Σ_i (d_i / (σ √n))² = RMSE² / σ²: the frame-level factor r_k, spread over its points,
    // counted once per plane cluster the frame touches (×m) when per_cluster is on.
    std::vector<int> clusters;
    for (const auto& a : used) clusters.push_back(a.cluster);
    std::sort(clusters.begin(), clusters.end());
    const double m = double(std::unique(clusters.begin(), clusters.end()) - clusters.begin());
    out[f].sigma = sigma;
    out[f].weight = std::sqrt(c.per_cluster ? m : 1.0) / (sigma * std::sqrt(double(used.size())));
  });
  return out;
}

}  // namespace

double planeMapThickness(const Problem& problem, const std::vector<Eigen::Isometry3d>& poses,
                         double planarity, const FineConfig& c, size_t* planes) {
  std::vector<std::vector<Eigen::Vector3d>> world;
  const auto map =
      buildPlaneMap(thinnedFrames(problem, c.map_points_per_frame), poses, planarity, c, world);
  if (planes) *planes = map.cluster_thickness.size();
  // Point-weighted mean of the leaves' thickness: a sharper map has thinner planes.
  double sum = 0.0, n = 0.0;
  for (const auto& leaf : map.leaves) sum += leaf.thickness * leaf.m.n, n += leaf.m.n;
  return n > 0 ? sum / n : 0.0;
}

StepResult fineIteration(const Problem& in, const std::vector<Eigen::Isometry3d>& start,
                         double planarity, const FineConfig& c, const CoarseConfig& graph,
                         ProgressSink& progress) {
  using namespace detail;
  const auto t0 = std::chrono::steady_clock::now();
  StepResult out;
  out.keyframe_poses = start;
  progress.report(0.05, "plane map");
  std::vector<std::vector<Eigen::Vector3d>> world;
  const auto frames = thinnedFrames(in, c.map_points_per_frame);
  const PlaneMap map = buildPlaneMap(frames, start, planarity, c, world);
  out.planes = map.cluster_thickness.size();
  double thick_sum = 0.0, thick_n = 0.0;
  for (const auto& leaf : map.leaves) thick_sum += leaf.thickness * leaf.m.n, thick_n += leaf.m.n;
  out.mean_thickness_m = thick_n > 0 ? thick_sum / thick_n : 0.0;

  ceres::Problem problem;
  Parameters x;
  TypedBlocks blocks;
  addPosesOdometryRtk(problem, in, start, graph, x, blocks);
  addLoops(problem, in, graph, x, blocks);
  const std::vector<FramePlanePoints> per_frame = framePlanePoints(map, frames, world, c);
  for (size_t f = 0; f < frames.size(); ++f) {
    const FramePlanePoints& used = per_frame[f];
    const double w = used.weight, sigma = used.sigma;
    out.plane_points += used.points.size();
    for (size_t s = 0; s < used.points.size(); s += kChunk) {
      auto* cost = new PlaneChunkCost;
      for (size_t i = 0; i < size_t(kChunk); ++i) {
        if (s + i < used.points.size()) {
          const PlanePoint& a = used.points[s + i];
          cost->point[i] = a.p, cost->normal[i] = a.n, cost->offset[i] = a.offset;
          cost->weight[i] = w;
        } else {
          cost->point[i].setZero(), cost->normal[i].setZero(), cost->offset[i] = 0;
          cost->weight[i] = 0;
        }
      }
      blocks["plane"].push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PlaneChunkCost, kChunk, 7>(cost),
          new ceres::HuberLoss(c.plane_huber * w * sigma), x.poses[f].data()));
    }
  }
  evaluateTypes(problem, blocks, out.factors, false);
  problem.Evaluate({}, &out.cost_before, nullptr, nullptr, nullptr);
  ProgressSink solve_progress = progress.child(0.1, 1.0);
  solveInto(problem, blocks, x, c.solver_iterations, solve_progress, "fine: planes", t0, out);
  return out;
}

std::vector<Eigen::Isometry3d> interpolatePoses(const std::vector<Eigen::Isometry3d>& from,
                                                const std::vector<Eigen::Isometry3d>& to,
                                                double fraction) {
  std::vector<Eigen::Isometry3d> out(from.size());
  for (size_t i = 0; i < from.size(); ++i) {
    const Eigen::Quaterniond q0(from[i].linear()), q1(to[i].linear());
    out[i].setIdentity();
    out[i].linear() = q0.slerp(fraction, q1).normalized().toRotationMatrix();
    out[i].translation() =
        (1.0 - fraction) * from[i].translation() + fraction * to[i].translation();
  }
  return out;
}

FineStepper::FineStepper(const Problem& problem, std::vector<Eigen::Isometry3d> start,
                         FineConfig config, CoarseConfig graph)
    : problem_(&problem),
      config_(std::move(config)),
      graph_(std::move(graph)),
      poses_(std::move(start)) {
  planarity_ = config_.planarity_start_m;
  thickness_ = planeMapThickness(*problem_, poses_, planarity_, config_);
  done_ = config_.max_iterations <= 0 || poses_.empty();
}

StepResult FineStepper::step(ProgressSink& progress) {
  if (done_) {
    StepResult none;
    none.keyframe_poses = poses_;
    none.message = "the fine stage has converged";
    return none;
  }
  auto result = fineIteration(*problem_, poses_, planarity_, config_, graph_, progress);
  if (result.cancelled) return result;
  ++iteration_;
  if (!result.ok) {
    done_ = true;
    result.keyframe_poses = poses_;
    return result;
  }
  // Judge the step on the map it produces, at the same planarity threshold; a thicker one is
  // shortened before it is given up.
  const double limit = thickness_ * (1.0 + config_.thicker_tolerance);
  const auto full_step = result.keyframe_poses;
  double after = planeMapThickness(*problem_, full_step, planarity_, config_);
  double fraction = 1.0;
  for (int b = 0; b < config_.backtrack_steps && after > limit; ++b) {
    fraction *= 0.5;
    result.keyframe_poses = interpolatePoses(poses_, full_step, fraction);
    after = planeMapThickness(*problem_, result.keyframe_poses, planarity_, config_);
  }
  if (after > limit) {
    result.ok = false;
    result.message = "the map got thicker (" + std::to_string(after) + " m > " +
                     std::to_string(thickness_) + " m): step dropped, the previous poses kept";
    result.keyframe_poses = poses_;
    done_ = true;
    return result;
  }
  if (fraction < 1.0)
    result.message += (result.message.empty() ? "" : "; ") + std::string("step shortened to ") +
                      std::to_string(fraction) + " of the solver's";
  const double change = std::abs(thickness_ - after) / std::max(1e-9, thickness_);
  poses_ = result.keyframe_poses;
  result.mean_thickness_m = after;
  const double next = std::max(config_.planarity_end_m, planarity_ * config_.tighten);
  done_ =
      (change < config_.convergence && next == planarity_) || iteration_ >= config_.max_iterations;
  planarity_ = next;
  if (!done_) thickness_ = planeMapThickness(*problem_, poses_, planarity_, config_);
  return result;
}

std::vector<StepResult> optimizeFine(const Problem& in, const std::vector<Eigen::Isometry3d>& start,
                                     const FineConfig& c, const CoarseConfig& graph,
                                     ProgressSink& progress) {
  std::vector<StepResult> steps;
  FineStepper stepper(in, start, c, graph);
  while (!stepper.done()) {
    const int it = stepper.iteration();
    ProgressSink step_progress =
        progress.child(double(it) / c.max_iterations, double(it + 1) / c.max_iterations,
                       "iteration " + std::to_string(it + 1) + ": ");
    steps.push_back(stepper.step(step_progress));
    if (steps.back().cancelled) break;
  }
  return steps;
}

}  // namespace umf::optim
