#pragma once
// Binary Triangle Combined (BTC) place descriptor, our implementation of the method of Yuan et
// al. (T-RO 2024), for keyframe submaps in a gravity-aligned frame.
//
// 1. Plane voxels: points hashed into cubic voxels; a voxel with enough points whose smallest
//    covariance eigenvalue is small is a plane (centre, normal).
// 2. Projection planes. Paper version (`LargestPlanes`): plane voxels merged by normal and
//    distance, the largest few kept, normals oriented to +z. Our default (`HorizontalGround`):
//    the submap is gravity-aligned, so project on the horizontal and measure heights above a
//    local ground model (the lowest return around each point): gently rolling terrain breaks
//    into many small planes and leaves the paper's version without a dominant plane.
// 3. Binary height-occupancy image per projection plane: cells of `image_cell_m`, one bit per
//    occupied height bin between `height_min_m` and `height_max_m`; a cell's summary is its
//    number of set bits.
// 4. Keypoints: the best cell of each `patch_cells`² patch with summary ≥ `summary_min`, placed
//    at the mean of its points, non-maximum suppression within `nms_radius_m`, the top
//    `max_keypoints` by summary.
// 5. Triangles from each keypoint and pairs of its `triangle_neighbours` nearest keypoints,
//    sides sorted and within [`side_min_m`, `side_max_m`], near-degenerate ones dropped; the
//    hash key is the quantised sorted sides.
// 6. Retrieval: the 27 neighbouring keys of each query triangle, gated on side distance and on
//    the Dice similarity of the vertices' bit vectors, votes per database frame.
// 7. Verification: a rigid transform from each sampled triangle pair (yaw only when
//    `gravity_aligned`), the transform most pairs agree with, then the plane-overlap score.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace umf::place {

enum class ProjectionMode { HorizontalGround, LargestPlanes };

struct BtcConfig {
  // Plane voxels.
  double plane_voxel_m = 2.0;
  int plane_min_points = 10;
  double plane_max_eigenvalue = 0.02;  ///< smallest covariance eigenvalue of a plane, m²
  // Projection planes.
  ProjectionMode projection = ProjectionMode::HorizontalGround;
  int projection_planes = 2;             ///< LargestPlanes: how many merged planes are kept
  double plane_merge_normal_deg = 10.0;  ///< LargestPlanes: normals closer than this merge
  double plane_merge_distance_m = 0.5;   ///< LargestPlanes: and offsets closer than this
  double ground_cell_m = 4.0;            ///< HorizontalGround: ground model cell
  int ground_window_cells = 2;           ///< ground = lowest return within ± this many cells
  // Occupancy image.
  double image_cell_m = 0.5;
  double height_bin_m = 0.25;
  double height_min_m = 0.3, height_max_m = 15.0;  ///< above the projection plane
  // Keypoints.
  int patch_cells = 5;
  int summary_min = 5;  ///< occupied height bins of a keypoint cell
  double nms_radius_m = 3.0;
  int max_keypoints = 200;
  // Triangles.
  int triangle_neighbours = 10;
  double side_min_m = 3.0, side_max_m = 50.0;
  double min_angle_deg = 5.0;  ///< triangles with a smaller angle are degenerate
  // Retrieval: a k-d tree over each triangle's key — its sorted sides and, weighted, its
  // vertices' mean occupied heights (side_tree.h). Each query triangle takes the nearest
  // `neighbours_per_triangle` entries within the ball among those within the side tolerance
  // (the tree prunes on it, and triangles of other shapes take no slot), then the similarity
  // gate: bounded work per triangle. The height part makes the nearest entries likely to pass
  // the similarity gate (few of the entries within the side tolerance alone do).
  double side_tolerance_m = 0.75;  ///< norm of the sorted-sides difference
  /// Nearest database triangles voted per query triangle. Fewer is faster on dense surveys but
  /// loses loops on sparse ones (docs/benchmarks.md, "Why the defaults").
  int neighbours_per_triangle = 32;
  int query_triangles = 0;              ///< query triangles searched, spread evenly; 0: all
  double height_key_weight = 1.0;       ///< weight of the vertices' mean heights in the key
  double height_key_tolerance_m = 2.0;  ///< the mean heights' part of the search ball
  double similarity_min = 0.5;          ///< mean Dice similarity of the three vertices' bits
  int candidates_per_query = 10;        ///< database frames verified per query
  int min_votes = 3;
  // Verification.
  bool gravity_aligned = true;      ///< triangle transforms are yaw + translation
  int verify_pairs = 60;            ///< triangle pairs tried as hypotheses
  double vertex_tolerance_m = 1.5;  ///< a pair agrees when all its vertices land this close
  int min_consistent_pairs = 4;
  double overlap_normal_deg = 12.0, overlap_distance_m = 0.6;
  double overlap_min = 0.4;  ///< plane-overlap acceptance
};

struct PlaneVoxel {
  Eigen::Vector3f centre, normal;
  int points = 0;
};

struct Keypoint {
  Eigen::Vector3f position;
  uint64_t bits = 0;  ///< occupied height bins
  int summary = 0;    ///< number of set bits
  int plane = 0;      ///< index of its projection plane
};

struct Triangle {
  Eigen::Vector3f sides;      ///< a ≤ b ≤ c
  int vertex[3] = {0, 0, 0};  ///< keypoint indices; vertex 0-1 is side a, 1-2 side b, 2-0 side c
};

struct BtcDescriptor {
  std::vector<PlaneVoxel> planes;
  std::vector<Keypoint> keypoints;
  std::vector<Triangle> triangles;
  int projection_planes = 0;
};

/// Triangles from each keypoint and pairs of its nearest neighbours (sides sorted, bounded,
/// degenerate ones dropped); the last step of extractBtc, public for tests and benchmarks.
std::vector<Triangle> btcTriangles(const std::vector<Keypoint>& keypoints, const BtcConfig& config);

/// The descriptor of a submap given in a gravity-aligned frame (x, y horizontal, z up).
BtcDescriptor extractBtc(const std::vector<Eigen::Vector3f>& points, const BtcConfig& config);

struct TrianglePair {
  uint32_t query_triangle = 0, db_triangle = 0;
};

struct BtcCandidate {
  size_t frame = 0;  ///< database frame index
  int votes = 0;
  std::vector<TrianglePair> pairs;
};

struct BtcMatch {
  bool ok = false;
  Eigen::Isometry3d T_db_query = Eigen::Isometry3d::Identity();
  int consistent_pairs = 0;
  double plane_overlap = 0.0;
};

/// Database of descriptors by global frame index (no limit on the number of frames).
class BtcDatabase {
 public:
  explicit BtcDatabase(BtcConfig config = {});
  ~BtcDatabase();
  BtcDatabase(BtcDatabase&&) noexcept;
  BtcDatabase& operator=(BtcDatabase&&) noexcept;

  /// Adds a descriptor; returns its frame index.
  size_t add(BtcDescriptor descriptor);
  /// Adds a descriptor the database does not copy (a survey's descriptors take gigabytes):
  /// it must outlive the database, unchanged.
  size_t addShared(const BtcDescriptor& descriptor);
  size_t size() const;
  /// Builds the search tree now (else the first query does): timing and concurrency are then
  /// the queries' own.
  void prepare() const;
  const BtcDescriptor& descriptor(size_t frame) const;
  /// Candidate frames for a query, best first; `accept(frame)` filters frames (e.g. the
  /// query's own neighbourhood) before voting.
  template <class Filter>
  std::vector<BtcCandidate> query(const BtcDescriptor& query, Filter accept) const {
    return queryImpl(query, [&](size_t frame) { return bool(accept(frame)); });
  }
  /// Candidates for several queries at once, each as query() gives them; `accepted[i]` is
  /// query i's frame filter as a table (frame -> nonzero when accepted; frames beyond its end
  /// rejected). All the batch's triangle searches run together, ordered by where they fall
  /// in the index and spread over the cores: far fewer cache misses than query by query.
  /// `search_thread_s`: the searches' time summed over threads. When `cancelled` returns true
  /// the searches stop within milliseconds and the candidates are incomplete.
  std::vector<std::vector<BtcCandidate>> queryBatch(
      const std::vector<const BtcDescriptor*>& queries,
      const std::vector<std::vector<uint8_t>>& accepted, double* search_thread_s = nullptr,
      const std::function<bool()>& cancelled = {}) const;
  BtcMatch verify(const BtcDescriptor& query, const BtcCandidate& candidate) const;

 private:
  std::vector<BtcCandidate> queryImpl(const BtcDescriptor& query,
                                      const std::function<bool(size_t)>& accept) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace umf::place
