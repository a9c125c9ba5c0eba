// The BTC descriptor and its database together (~520 lines): the database's keys, votes and
// geometric verification are built from the same triangle key and binary summaries that the
// extraction writes, so both halves change together when the descriptor does.
#include "place/btc.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <mutex>
#include <set>
#include <unordered_map>
#include <utility>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "common/rigid_align.h"
#include "place/side_tree.h"
#include "place/voxel_grid.h"
#include "place/voxel_table.h"

namespace umf::place {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Moments {
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  void add(const Eigen::Vector3d& p) { ++n, sum += p, outer += p * p.transpose(); }
};

// +z hemisphere; horizontal normals point to +x, then +y, so the orientation is unique.
Eigen::Vector3f orientNormal(Eigen::Vector3f n) {
  const bool flip = n.z() < -1e-4f || (std::abs(n.z()) <= 1e-4f &&
                                       (n.x() < -1e-4f || (std::abs(n.x()) <= 1e-4f && n.y() < 0)));
  return flip ? Eigen::Vector3f(-n) : n;
}

std::vector<PlaneVoxel> planeVoxels(const std::vector<Eigen::Vector3f>& points,
                                    const BtcConfig& c) {
  std::vector<VoxelKey> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    keys[i] = voxelKey(voxelIndex(points[i], float(c.plane_voxel_m)));
  VoxelTable<Moments> voxels;
  voxels.updateEach(keys, [&](Moments& m, size_t i) { m.add(points[i].cast<double>()); });
  std::vector<std::pair<VoxelKey, PlaneVoxel>> planes;
  for (size_t v = 0; v < voxels.size(); ++v) {
    const VoxelKey key = voxels.keys()[v];
    const Moments& m = voxels.values()[v];
    if (m.n < c.plane_min_points) continue;
    const Eigen::Vector3d mean = m.sum / m.n;
    const Eigen::Matrix3d cov = m.outer / m.n - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.eigenvalues()(0) > c.plane_max_eigenvalue) continue;
    planes.push_back(
        {key, {mean.cast<float>(), orientNormal(eig.eigenvectors().col(0).cast<float>()), m.n}});
  }
  // By key, so that the planes' order does not depend on the points' order.
  std::sort(planes.begin(), planes.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<PlaneVoxel> out;
  out.reserve(planes.size());  // kept with the keyframe: no spare capacity
  for (auto& p : planes) out.push_back(p.second);
  return out;
}

struct ProjectionPlane {
  Eigen::Vector3f normal, u, v;
  float offset = 0.0f;  ///< height of a point = normal·p − offset (LargestPlanes)
};

std::vector<ProjectionPlane> largestPlanes(const std::vector<PlaneVoxel>& planes,
                                           const BtcConfig& c) {
  struct Group {
    Eigen::Vector3f normal_sum = Eigen::Vector3f::Zero(), centre_sum = Eigen::Vector3f::Zero();
    int points = 0;
    Eigen::Vector3f normal() const { return normal_sum.normalized(); }
    Eigen::Vector3f centre() const { return centre_sum / float(points); }
  };
  std::vector<size_t> order(planes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return planes[a].points > planes[b].points; });
  const float cos_max = float(std::cos(c.plane_merge_normal_deg * kPi / 180.0));
  std::vector<Group> groups;
  for (size_t i : order) {
    const auto& p = planes[i];
    Group* target = nullptr;
    for (auto& g : groups) {
      const Eigen::Vector3f n = g.normal();
      if (n.dot(p.normal) > cos_max &&
          std::abs(n.dot(p.centre - g.centre())) < c.plane_merge_distance_m) {
        target = &g;
        break;
      }
    }
    if (!target) target = &groups.emplace_back();
    target->normal_sum += p.normal * float(p.points);
    target->centre_sum += p.centre * float(p.points);
    target->points += p.points;
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.points > b.points; });
  std::vector<ProjectionPlane> out;
  for (const auto& g : groups) {
    if (int(out.size()) >= c.projection_planes) break;
    ProjectionPlane plane;
    plane.normal = orientNormal(g.normal());
    const Eigen::Vector3f ref =
        std::abs(plane.normal.z()) < 0.9f ? Eigen::Vector3f::UnitZ() : Eigen::Vector3f::UnitX();
    plane.u = plane.normal.cross(ref).normalized();
    plane.v = plane.normal.cross(plane.u);
    plane.offset = plane.normal.dot(g.centre());
    out.push_back(plane);
  }
  return out;
}

// Lowest return within ± window ground cells, per ground cell (the HorizontalGround model).
class GroundModel {
  struct Lowest {
    float z = INFINITY;
  };

 public:
  GroundModel(const std::vector<Eigen::Vector3f>& points, const BtcConfig& c)
      : cell_(float(c.ground_cell_m)) {
    std::vector<VoxelKey> keys(points.size());
    for (size_t i = 0; i < points.size(); ++i) keys[i] = key(points[i]);
    VoxelTable<Lowest> lowest;
    lowest.updateEach(keys, [&](Lowest& l, size_t i) { l.z = std::min(l.z, points[i].z()); });
    const int w = c.ground_window_cells;
    for (size_t v = 0; v < lowest.size(); ++v) {
      const VoxelKey k = lowest.keys()[v];
      const float z = lowest.values()[v].z;
      const int i = cellX(k), j = cellY(k);
      for (int di = -w; di <= w; ++di)
        for (int dj = -w; dj <= w; ++dj) {
          float& g = ground_[voxelKey(i + di, j + dj, 0)].z;
          g = std::min(g, z);
        }
    }
  }
  /// Each point's height above the ground, NaN where the model has no ground.
  std::vector<float> heights(const std::vector<Eigen::Vector3f>& points) const {
    std::vector<VoxelKey> keys(points.size());
    for (size_t i = 0; i < points.size(); ++i) keys[i] = key(points[i]);
    std::vector<float> out(points.size());
    ground_.findEach(keys, [&](const Lowest* g, size_t i) {
      out[i] = g ? points[i].z() - g->z : std::numeric_limits<float>::quiet_NaN();
    });
    return out;
  }

 private:
  VoxelKey key(const Eigen::Vector3f& p) const {
    return voxelKey(int(std::floor(p.x() / cell_)), int(std::floor(p.y() / cell_)), 0);
  }
  static int signExtend(uint64_t v) { return int(int64_t(v << 43) >> 43); }
  static int cellX(VoxelKey k) { return signExtend(k >> 42); }
  static int cellY(VoxelKey k) { return signExtend(k >> 21); }
  float cell_;
  VoxelTable<Lowest> ground_;
};

struct Cell {
  uint64_t bits = 0;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  int n = 0;
  int i = 0, j = 0;
};

// Occupancy cells of one projection plane, from each point's height above it (NaN: none).
std::vector<Cell> occupancyCells(const std::vector<Eigen::Vector3f>& points,
                                 const std::vector<float>& heights, const ProjectionPlane& plane,
                                 const BtcConfig& c) {
  const float cell = float(c.image_cell_m), bin = float(c.height_bin_m);
  const int bins = std::min(64, int(std::ceil((c.height_max_m - c.height_min_m) / bin)));
  struct Binned {
    uint32_t point;
    int bin, i, j;
  };
  std::vector<Binned> binned;
  std::vector<VoxelKey> keys;
  for (uint32_t k = 0; k < points.size(); ++k) {
    const float h = heights[k];
    if (!(h >= c.height_min_m)) continue;  // NaN too
    const int b = int((h - float(c.height_min_m)) / bin);
    if (b >= bins) continue;
    const Eigen::Vector3f& p = points[k];
    const int i = int(std::floor(plane.u.dot(p) / cell)),
              j = int(std::floor(plane.v.dot(p) / cell));
    binned.push_back({k, b, i, j});
    keys.push_back(voxelKey(i, j, 0));
  }
  VoxelTable<Cell> cells;
  cells.updateEach(keys, [&](Cell& cl, size_t k) {
    const Binned& e = binned[k];
    cl.bits |= uint64_t(1) << e.bin;
    cl.sum += points[e.point];
    ++cl.n;
    cl.i = e.i, cl.j = e.j;
  });
  std::vector<Cell> out = std::move(cells.values());
  std::sort(out.begin(), out.end(),
            [](const Cell& a, const Cell& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return out;
}

int floorDiv(int a, int b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

std::vector<Keypoint> patchKeypoints(const std::vector<Cell>& cells, int plane,
                                     const BtcConfig& c) {
  VoxelTable<const Cell*> best;  // patch -> best cell
  for (const auto& cl : cells) {
    const int summary = std::popcount(cl.bits);
    if (summary < c.summary_min) continue;
    const auto key = voxelKey(floorDiv(cl.i, c.patch_cells), floorDiv(cl.j, c.patch_cells), 0);
    const Cell*& b = best[key];
    if (!b || std::popcount(b->bits) < summary) b = &cl;
  }
  std::vector<Keypoint> out;
  for (const Cell* cl : best.values())
    out.push_back({cl->sum / float(cl->n), cl->bits, std::popcount(cl->bits), plane});
  return out;
}

std::vector<Keypoint> suppressAndCut(std::vector<Keypoint> keypoints, const BtcConfig& c) {
  std::sort(keypoints.begin(), keypoints.end(), [](const Keypoint& a, const Keypoint& b) {
    if (a.summary != b.summary) return a.summary > b.summary;
    if (a.position.x() != b.position.x()) return a.position.x() < b.position.x();
    return a.position.y() < b.position.y();
  });
  std::vector<Keypoint> kept;
  const float r2 = float(c.nms_radius_m * c.nms_radius_m);
  for (const auto& k : keypoints) {
    if (int(kept.size()) >= c.max_keypoints) break;
    bool near = false;
    for (const auto& other : kept) near = near || (other.position - k.position).squaredNorm() < r2;
    if (!near) kept.push_back(k);
  }
  return kept;
}

double smallestAngleDeg(double a, double b, double c) {
  // The smallest angle is opposite the shortest side a.
  const double cos_a = std::clamp((b * b + c * c - a * a) / (2.0 * b * c), -1.0, 1.0);
  return std::acos(cos_a) * 180.0 / kPi;
}

std::vector<Triangle> buildTriangles(const std::vector<Keypoint>& kp, const BtcConfig& c) {
  std::set<std::array<int, 3>> seen;
  std::vector<Triangle> out;
  const int n = int(kp.size());
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<float, int>> near;
    for (int j = 0; j < n; ++j)
      if (j != i) near.push_back({(kp[j].position - kp[i].position).squaredNorm(), j});
    const int k = std::min<int>(c.triangle_neighbours, int(near.size()));
    std::partial_sort(near.begin(), near.begin() + k, near.end());
    for (int a = 0; a < k; ++a)
      for (int b = a + 1; b < k; ++b) {
        std::array<int, 3> v = {i, near[size_t(a)].second, near[size_t(b)].second};
        std::sort(v.begin(), v.end());
        if (!seen.insert(v).second) continue;
        // Order the vertices so that |v0 v1| ≤ |v1 v2| ≤ |v2 v0|.
        std::array<int, 3> perm = v;
        bool found = false;
        Eigen::Vector3f sides;
        do {
          const auto& p0 = kp[size_t(perm[0])].position;
          const auto& p1 = kp[size_t(perm[1])].position;
          const auto& p2 = kp[size_t(perm[2])].position;
          sides = {(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()};
          found = sides[0] <= sides[1] && sides[1] <= sides[2];
        } while (!found && std::next_permutation(perm.begin(), perm.end()));
        if (!found) continue;
        if (sides[0] < c.side_min_m || sides[2] > c.side_max_m) continue;
        if (smallestAngleDeg(sides[0], sides[1], sides[2]) < c.min_angle_deg) continue;
        Triangle t;
        t.sides = sides;
        for (int q = 0; q < 3; ++q) t.vertex[q] = perm[size_t(q)];
        out.push_back(t);
      }
  }
  return out;
}

double dice(uint64_t a, uint64_t b) {
  const int total = std::popcount(a) + std::popcount(b);
  return total ? 2.0 * std::popcount(a & b) / total : 0.0;
}

// Mean index of the occupied height bins, in metres above the image's lowest bin.
float meanHeight(uint64_t bits, double bin_m) {
  int sum = 0;
  for (uint64_t b = bits; b; b &= b - 1) sum += std::countr_zero(b);
  const int n = std::popcount(bits);
  return n ? float(bin_m * double(sum) / double(n)) : 0.0f;
}

TriangleKey triangleKey(const Eigen::Vector3f& sides, const uint64_t bits[3], const BtcConfig& c) {
  const double w = c.height_key_weight;
  TriangleKey key;
  key.head<3>() = sides;
  for (int k = 0; k < 3; ++k) key[3 + k] = float(w) * meanHeight(bits[k], c.height_bin_m);
  return key;
}

}  // namespace

std::vector<Triangle> btcTriangles(const std::vector<Keypoint>& keypoints, const BtcConfig& c) {
  return buildTriangles(keypoints, c);
}

BtcDescriptor extractBtc(const std::vector<Eigen::Vector3f>& points, const BtcConfig& c) {
  BtcDescriptor d;
  d.planes = planeVoxels(points, c);
  std::vector<Keypoint> candidates;
  if (c.projection == ProjectionMode::HorizontalGround) {
    const GroundModel ground(points, c);
    ProjectionPlane horizontal{Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitX(),
                               Eigen::Vector3f::UnitY(), 0.0f};
    const auto cells = occupancyCells(points, ground.heights(points), horizontal, c);
    candidates = patchKeypoints(cells, 0, c);
    d.projection_planes = 1;
  } else {
    const auto planes = largestPlanes(d.planes, c);
    for (size_t k = 0; k < planes.size(); ++k) {
      const auto& plane = planes[k];
      std::vector<float> heights(points.size());
      for (size_t i = 0; i < points.size(); ++i)
        heights[i] = plane.normal.dot(points[i]) - plane.offset;
      const auto cells = occupancyCells(points, heights, plane, c);
      const auto kp = patchKeypoints(cells, int(k), c);
      candidates.insert(candidates.end(), kp.begin(), kp.end());
    }
    d.projection_planes = int(planes.size());
  }
  d.keypoints = suppressAndCut(std::move(candidates), c);
  d.triangles = btcTriangles(d.keypoints, c);
  // Kept for the whole run, thousands of them: no spare capacity left from growing.
  d.keypoints.shrink_to_fit(), d.triangles.shrink_to_fit();
  return d;
}

struct BtcDatabase::Impl {
  BtcConfig config;
  std::vector<const BtcDescriptor*> frames;  // the owned ones or the caller's
  std::deque<BtcDescriptor> owned;           // descriptors given by value (addresses stable)
  // Built from the frames on the first query after an add (so a database grown after a query
  // has the tree of one built at once); queries may then run concurrently.
  mutable std::mutex tree_mutex;
  mutable std::atomic<bool> tree_current{false};
  mutable SideTree tree;
  // Frame f holds the entries [first_triangle[f], first_triangle[f + 1]).
  std::vector<uint32_t> first_triangle{0};

  const SideTree& currentTree() const {
    if (!tree_current.load(std::memory_order_acquire)) {
      std::lock_guard lock(tree_mutex);
      if (!tree_current.load(std::memory_order_relaxed)) {
        // The build runs on all cores; isolated, so that this thread, holding the lock, does
        // not take up another query's task meanwhile (which would wait on the lock for ever).
        oneapi::tbb::this_task_arena::isolate([&] { tree = buildTree(); });
        tree_current.store(true, std::memory_order_release);
      }
    }
    return tree;
  }

  // Entry i is a triangle of frame f (first_triangle[f] <= i < first_triangle[f + 1]).
  std::pair<uint32_t, uint32_t> frameAndTriangle(size_t i) const {
    const auto next = std::upper_bound(first_triangle.begin(), first_triangle.end(), uint32_t(i));
    const auto f = uint32_t(next - first_triangle.begin() - 1);
    return {f, uint32_t(i - first_triangle[f])};
  }

  SideRef ref(size_t i) const {
    const auto [f, t] = frameAndTriangle(i);
    const BtcDescriptor& d = *frames[f];
    SideRef r;
    r.frame = f, r.triangle = t;
    for (int k = 0; k < 3; ++k) r.bits[k] = d.keypoints[size_t(d.triangles[t].vertex[k])].bits;
    return r;
  }

  SideTree buildTree() const {
    return SideTree(
        first_triangle.back(),
        [&](size_t i) {
          const SideRef r = ref(i);
          return triangleKey(frames[r.frame]->triangles[r.triangle].sides, r.bits, config);
        },
        [&](size_t i) { return ref(i); });
  }
};

BtcDatabase::BtcDatabase(BtcConfig config) : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
}
BtcDatabase::~BtcDatabase() = default;
BtcDatabase::BtcDatabase(BtcDatabase&&) noexcept = default;
BtcDatabase& BtcDatabase::operator=(BtcDatabase&&) noexcept = default;

size_t BtcDatabase::add(BtcDescriptor descriptor) {
  return addShared(impl_->owned.emplace_back(std::move(descriptor)));
}

size_t BtcDatabase::addShared(const BtcDescriptor& descriptor) {
  const size_t frame = impl_->frames.size();
  impl_->frames.push_back(&descriptor);
  impl_->first_triangle.push_back(impl_->first_triangle.back() +
                                  uint32_t(descriptor.triangles.size()));
  impl_->tree_current.store(false, std::memory_order_release);
  return frame;
}

void BtcDatabase::prepare() const {
  impl_->currentTree();
}

size_t BtcDatabase::size() const {
  return impl_->frames.size();
}
const BtcDescriptor& BtcDatabase::descriptor(size_t frame) const {
  return *impl_->frames[frame];
}

namespace {

// One triangle search of a query batch: the query, its triangle, the triangle's key and bits,
// and the tree cell the key falls in.
struct TriangleSearch {
  uint32_t cell = 0, query = 0, triangle = 0;
  uint64_t bits[3] = {0, 0, 0};
  TriangleKey key;
};

// Every query's searches, query by query: at most `query_triangles` of its triangles, spread
// evenly over its list (which runs keypoint by keypoint, strongest first), so that a dense
// submap's thousands of triangles vote with a bounded share. Query i's searches are
// [first[i], first[i + 1]).
std::vector<TriangleSearch> batchSearches(const std::vector<const BtcDescriptor*>& queries,
                                          const SideTree& tree, const BtcConfig& c,
                                          std::vector<size_t>& first) {
  std::vector<TriangleSearch> searches;
  first.assign(queries.size() + 1, 0);
  for (size_t qi = 0; qi < queries.size(); ++qi) {
    const BtcDescriptor& q = *queries[qi];
    const size_t n_query = q.triangles.size();
    const size_t used =
        c.query_triangles > 0 ? std::min(n_query, size_t(c.query_triangles)) : n_query;
    for (size_t u = 0; u < used; ++u) {
      TriangleSearch& s = searches.emplace_back();
      s.query = uint32_t(qi);
      s.triangle = uint32_t(used == n_query ? u : u * n_query / used);
      const Triangle& qt = q.triangles[s.triangle];
      for (int v = 0; v < 3; ++v) s.bits[v] = q.keypoints[size_t(qt.vertex[v])].bits;
      s.key = triangleKey(qt.sides, s.bits, c);
      s.cell = tree.cellOf(s.key);
    }
    first[qi + 1] = searches.size();
  }
  return searches;
}

// Searches [begin, end)'s gated neighbours (`k` slots each in `similar`, `count` used) voted in
// that order: a vote and a triangle pair per neighbour for its frame; the frames with enough
// votes, best first.
std::vector<BtcCandidate> votedCandidates(const std::vector<TriangleSearch>& searches, size_t begin,
                                          size_t end, const std::vector<uint32_t>& similar,
                                          const std::vector<uint32_t>& count, size_t k,
                                          const SideTree& tree, const BtcConfig& c) {
  constexpr size_t kMaxPairs = 400;  // per frame, enough for verification
  std::unordered_map<size_t, BtcCandidate> by_frame;
  for (size_t i = begin; i < end; ++i)
    for (size_t j = 0; j < count[i]; ++j) {
      const SideRef& ref = tree.entries()[similar[i * k + j]];
      auto& cand = by_frame[ref.frame];
      cand.frame = ref.frame;
      ++cand.votes;
      if (cand.pairs.size() < kMaxPairs) cand.pairs.push_back({searches[i].triangle, ref.triangle});
    }
  std::vector<BtcCandidate> list;
  for (auto& [f, cand] : by_frame)
    if (cand.votes >= c.min_votes) list.push_back(std::move(cand));
  std::sort(list.begin(), list.end(), [](const BtcCandidate& a, const BtcCandidate& b) {
    return a.votes != b.votes ? a.votes > b.votes : a.frame < b.frame;
  });
  if (int(list.size()) > c.candidates_per_query) list.resize(size_t(c.candidates_per_query));
  return list;
}

}  // namespace

std::vector<BtcCandidate> BtcDatabase::queryImpl(const BtcDescriptor& q,
                                                 const std::function<bool(size_t)>& accept) const {
  std::vector<uint8_t> accepted(impl_->frames.size());
  for (size_t f = 0; f < accepted.size(); ++f) accepted[f] = accept(f) ? 1 : 0;
  return std::move(queryBatch({&q}, {std::move(accepted)}).front());
}

std::vector<std::vector<BtcCandidate>> BtcDatabase::queryBatch(
    const std::vector<const BtcDescriptor*>& queries,
    const std::vector<std::vector<uint8_t>>& accepted, double* search_thread_s,
    const std::function<bool()>& cancelled) const {
  const auto& c = impl_->config;
  const SideTree& tree = impl_->currentTree();
  // The search ball: the side tolerance and, weighted, the heights' tolerance.
  const double height_radius = c.height_key_weight * c.height_key_tolerance_m;
  const float radius = float(std::hypot(c.side_tolerance_m, height_radius));
  const size_t k = size_t(std::max(0, c.neighbours_per_triangle));
  std::vector<size_t> first;
  const auto searches = batchSearches(queries, tree, c, first);
  // The searches run in the order of the tree cells their keys fall in, over all the queries
  // of the batch: consecutive searches then visit cells still in the cache (the tree is far
  // larger than it). Each keeps its neighbours that pass the similarity gate, and they are
  // voted afterwards in each query's own triangle order, which the candidates' pair lists, and
  // so the verification, depend on.
  std::vector<uint32_t> order(searches.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return searches[a].cell < searches[b].cell; });
  std::vector<uint32_t> similar(searches.size() * k);  // per search: k slots of entries
  std::vector<uint32_t> similar_count(searches.size(), 0);
  std::atomic<long> search_ns{0};
  const size_t grain = std::max<size_t>(256, order.size() / 16);
  oneapi::tbb::parallel_for(
      oneapi::tbb::blocked_range<size_t>(0, order.size(), grain),
      [&](const oneapi::tbb::blocked_range<size_t>& range) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<SideNeighbour> near;
        for (size_t o = range.begin(); o < range.end(); ++o) {
          // A batch takes seconds: Cancel is looked at every few hundred searches (~10 ms).
          if (o % 256 == 0 && cancelled && cancelled()) break;
          const uint32_t i = order[o];
          const TriangleSearch& s = searches[i];
          tree.nearest(s.key, radius, float(c.side_tolerance_m), int(k), accepted[s.query], near);
          uint32_t count = 0;
          for (const auto& n : near) {
            const SideRef& ref = tree.entries()[n.entry];
            const double similarity = (dice(s.bits[0], ref.bits[0]) + dice(s.bits[1], ref.bits[1]) +
                                       dice(s.bits[2], ref.bits[2])) /
                                      3.0;
            if (similarity >= c.similarity_min) similar[i * k + count++] = n.entry;
          }
          similar_count[i] = count;
        }
        search_ns += long(std::chrono::nanoseconds(std::chrono::steady_clock::now() - t0).count());
      });
  if (search_thread_s) *search_thread_s = 1e-9 * double(search_ns.load());
  std::vector<std::vector<BtcCandidate>> out(queries.size());
  oneapi::tbb::parallel_for(size_t(0), queries.size(), [&](size_t qi) {
    out[qi] =
        votedCandidates(searches, first[qi], first[qi + 1], similar, similar_count, k, tree, c);
  });
  return out;
}

BtcMatch BtcDatabase::verify(const BtcDescriptor& q, const BtcCandidate& cand) const {
  const auto& c = impl_->config;
  const auto& db = *impl_->frames[cand.frame];
  auto vertices = [&](const TrianglePair& pair, std::vector<Eigen::Vector3d>& src,
                      std::vector<Eigen::Vector3d>& dst) {
    const Triangle& qt = q.triangles[pair.query_triangle];
    const Triangle& dt = db.triangles[pair.db_triangle];
    for (int k = 0; k < 3; ++k) {
      src.push_back(q.keypoints[size_t(qt.vertex[k])].position.cast<double>());
      dst.push_back(db.keypoints[size_t(dt.vertex[k])].position.cast<double>());
    }
  };
  const auto mode = c.gravity_aligned ? AlignMode::YawOnly : AlignMode::Full;
  const double tol2 = c.vertex_tolerance_m * c.vertex_tolerance_m;
  auto consistentPairs = [&](const Eigen::Isometry3d& T) {
    std::vector<size_t> agree;
    for (size_t p = 0; p < cand.pairs.size(); ++p) {
      std::vector<Eigen::Vector3d> src, dst;
      vertices(cand.pairs[p], src, dst);
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k)
        ok = (T * src[size_t(k)] - dst[size_t(k)]).squaredNorm() < tol2;
      if (ok) agree.push_back(p);
    }
    return agree;
  };
  BtcMatch best;
  std::vector<size_t> best_agree;
  const size_t tries = std::min<size_t>(size_t(c.verify_pairs), cand.pairs.size());
  for (size_t s = 0; s < tries; ++s) {
    const size_t p = s * cand.pairs.size() / tries;
    std::vector<Eigen::Vector3d> src, dst;
    vertices(cand.pairs[p], src, dst);
    const auto fit = rigidAlign(src, dst, mode);
    if (!fit.ok) continue;
    auto agree = consistentPairs(fit.T_dst_src);
    if (agree.size() > best_agree.size())
      best_agree = std::move(agree), best.T_db_query = fit.T_dst_src;
  }
  best.consistent_pairs = int(best_agree.size());
  if (best.consistent_pairs < c.min_consistent_pairs) return best;
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t p : best_agree) vertices(cand.pairs[p], src, dst);
  const auto refined = rigidAlign(src, dst, mode);
  if (refined.ok) best.T_db_query = refined.T_dst_src;

  // Plane overlap: the share of query plane voxels that land on a database plane.
  std::unordered_map<VoxelKey, std::vector<uint32_t>> db_planes;
  const float voxel = float(c.plane_voxel_m);
  for (size_t i = 0; i < db.planes.size(); ++i)
    db_planes[voxelKey(voxelIndex(db.planes[i].centre, voxel))].push_back(uint32_t(i));
  const Eigen::Isometry3f T = best.T_db_query.cast<float>();
  const float cos_max = float(std::cos(c.overlap_normal_deg * kPi / 180.0));
  int matched = 0;
  for (const auto& plane : q.planes) {
    const Eigen::Vector3f centre = T * plane.centre, normal = T.linear() * plane.normal;
    const Eigen::Vector3i cell = voxelIndex(centre, voxel);
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = db_planes.find(voxelKey(cell + Eigen::Vector3i(dx, dy, dz)));
          if (it == db_planes.end()) continue;
          for (uint32_t i : it->second) {
            const auto& d = db.planes[i];
            if (std::abs(d.normal.dot(normal)) > cos_max &&
                std::abs(d.normal.dot(centre - d.centre)) < c.overlap_distance_m &&
                (centre - d.centre).norm() < 1.5f * voxel) {
              found = true;
              break;
            }
          }
        }
    matched += found;
  }
  best.plane_overlap = q.planes.empty() ? 0.0 : double(matched) / double(q.planes.size());
  best.ok = best.plane_overlap >= c.overlap_min;
  return best;
}

}  // namespace umf::place
