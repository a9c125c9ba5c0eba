#pragma once
// A static k-d tree over BTC triangle keys (sorted sides, weighted vertex heights). Retrieval
// asks it for a bounded number of nearest triangles per query triangle, so a query costs
// about O(k log N) in the number N of database triangles instead of scanning hash buckets
// whose occupancy grows linearly with the database.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

namespace umf::place {

/// The index key of a triangle: its sorted sides, then its vertices' mean occupied heights
/// scaled by a weight (the similarity gate's proxy; see BtcConfig::height_key_weight).
using TriangleKey = Eigen::Matrix<float, 6, 1>;

/// A triangle as it goes into the tree.
struct SideEntry {
  TriangleKey key = TriangleKey::Zero();  ///< its first three coordinates are the sides
  uint32_t frame = 0, triangle = 0;
  uint64_t bits[3] = {0, 0, 0};  ///< the vertices' occupancy bits
};

/// A triangle as the tree keeps it: what a search's caller reads of a neighbour. Its key lives
/// only in the tree's leaf blocks (at survey scale 10⁷ entries: 32 bytes instead of 56).
struct SideRef {
  /// The vertices' occupancy bits, kept inline: the similarity gate then needs no access to
  /// the frame's keypoints (a cache miss per neighbour otherwise).
  uint64_t bits[3] = {0, 0, 0};
  uint32_t frame = 0, triangle = 0;
};

struct SideNeighbour {
  uint32_t entry = 0;  ///< index into the tree's entries()
  float distance2 = 0.0f;
};

class SideTree {
 public:
  SideTree() = default;
  explicit SideTree(const std::vector<SideEntry>& entries);
  /// Over `count` entries given by `key(i)` and `ref(i)`, each asked for once: the tree keeps
  /// no copy of its input, and at its peak holds about 64 bytes per entry (10⁷ at survey scale).
  SideTree(size_t count, const std::function<TriangleKey(size_t)>& key,
           const std::function<SideRef(size_t)>& ref);

  /// The `k` entries nearest to `key` within `radius` whose sides (the key's first three
  /// coordinates) are within `side_radius` of the key's and whose frame passes `accept`,
  /// nearest first. Entries failing either test are skipped without taking a slot, so
  /// excluded neighbours of the query and triangles of other shapes cannot crowd out the
  /// others, and cells beyond the side radius are not searched.
  void nearest(const TriangleKey& key, float radius, float side_radius, int k,
               const std::function<bool(uint32_t frame)>& accept,
               std::vector<SideNeighbour>& out) const;
  /// The same with the filter as a table, frame -> nonzero when accepted (frames beyond its
  /// end are rejected): no call per entry, for the retrieval's inner loop.
  void nearest(const TriangleKey& key, float radius, float side_radius, int k,
               const std::vector<uint8_t>& accepted_frames, std::vector<SideNeighbour>& out) const;

  /// The leaf cell that holds `key` (an index in depth-first order, so neighbouring cells
  /// have close indices): searches made in this order reuse the cells still in the cache.
  uint32_t cellOf(const TriangleKey& key) const;

  const std::vector<SideRef>& entries() const { return refs_; }
  size_t size() const { return refs_.size(); }

 private:
  struct Node {
    int axis = -1;  ///< split axis; -1 for a leaf
    float split = 0.0f;
    uint32_t begin = 0, end = 0;  ///< leaf: entry range; inner: children indices
  };
  /// The subtree over order[begin, end), which it sorts into the tree's order, into the nodes
  /// from `index` on; `sizes` holds nodesFor() of every subtree size above a leaf's.
  void build(const std::vector<TriangleKey>& keys, std::vector<uint32_t>& order, uint32_t begin,
             uint32_t end, uint32_t index, const std::unordered_map<uint32_t, uint32_t>& sizes);
  static uint32_t nodesFor(uint32_t entries, std::unordered_map<uint32_t, uint32_t>& known);
  /// visit(leaf block, entries in the leaf, index in the leaf, entry index) for every entry.
  template <class Visit>
  void forEachLeafEntry(Visit visit);
  template <class Accept>
  void search(const TriangleKey& key, float radius, float side_radius, int k, const Accept& accept,
              std::vector<SideNeighbour>& out) const;

  std::vector<SideRef> refs_;  ///< the entries in the tree's order, without their keys
  static constexpr int kKeyDims = TriangleKey::RowsAtCompileTime;
  static constexpr int kSideDims = 3;  ///< the sorted sides lead the key
  /// The entries' keys and frames leaf by leaf, one row per key axis and a last row of frames
  /// (their bits), so that a leaf scan reads one contiguous block: a leaf [b, e) holds axis d
  /// of entry b + j at 7 b + d (e − b) + j.
  static constexpr int kBlockDims = kKeyDims + 1;
  std::vector<float> blocks_;
  std::vector<Node> nodes_;
};

}  // namespace umf::place
