#include "place/side_tree.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>

#include <algorithm>
#include <bit>
#include <iterator>

namespace umf::place {
namespace {

constexpr uint32_t kLeafSize = 32;

// The k best so far as a max-heap on distance: the root is the current k-th nearest.
struct BoundedNearest {
  std::vector<SideNeighbour>& best;
  size_t k;
  float radius2;

  static bool closer(const SideNeighbour& a, const SideNeighbour& b) {
    return a.distance2 < b.distance2;
  }
  float worst() const { return best.size() < k ? radius2 : best.front().distance2; }
  void offer(uint32_t entry, float distance2) {
    if (distance2 > worst()) return;
    if (best.size() == k) std::pop_heap(best.begin(), best.end(), closer), best.pop_back();
    best.push_back({entry, distance2});
    std::push_heap(best.begin(), best.end(), closer);
  }
  void finish() { std::sort_heap(best.begin(), best.end(), closer); }
};

}  // namespace

SideTree::SideTree(const std::vector<SideEntry>& entries)
    : SideTree(
          entries.size(), [&](size_t i) { return entries[i].key; },
          [&](size_t i) {
            SideRef r;
            std::copy(std::begin(entries[i].bits), std::end(entries[i].bits), r.bits);
            r.frame = entries[i].frame, r.triangle = entries[i].triangle;
            return r;
          }) {}

// The keys and an index order first (28 bytes an entry), the tree built by reordering the
// indices; the keys go into the leaf blocks and are dropped, then the refs are taken in the
// tree's order (the order and blocks, 32 bytes, with the refs' 32).
SideTree::SideTree(size_t count, const std::function<TriangleKey(size_t)>& key,
                   const std::function<SideRef(size_t)>& ref) {
  if (count == 0) return;
  std::vector<uint32_t> order(count);
  {
    std::vector<TriangleKey> keys(count);
    oneapi::tbb::parallel_for(size_t(0), count,
                              [&](size_t i) { keys[i] = key(i), order[i] = uint32_t(i); });
    std::unordered_map<uint32_t, uint32_t> sizes;
    nodes_.resize(nodesFor(uint32_t(count), sizes));
    build(keys, order, 0, uint32_t(count), 0, sizes);
    blocks_.resize(size_t(kBlockDims) * count);
    forEachLeafEntry([&](float* block, uint32_t count_in_leaf, uint32_t j, uint32_t entry) {
      for (int d = 0; d < kKeyDims; ++d) block[d * count_in_leaf + j] = keys[order[entry]][d];
    });
  }
  refs_.resize(count);
  oneapi::tbb::parallel_for(size_t(0), count, [&](size_t i) { refs_[i] = ref(order[i]); });
  forEachLeafEntry([&](float* block, uint32_t count_in_leaf, uint32_t j, uint32_t entry) {
    block[kKeyDims * count_in_leaf + j] = std::bit_cast<float>(refs_[entry].frame);
  });
}

// The nodes of a subtree over n entries: a leaf, or a node and the subtrees over its halves.
// Halves differ by at most one entry, so a tree has two sizes per level: `known` keeps them.
uint32_t SideTree::nodesFor(uint32_t n, std::unordered_map<uint32_t, uint32_t>& known) {
  if (n <= kLeafSize) return 1;
  if (const auto it = known.find(n); it != known.end()) return it->second;
  const uint32_t nodes = 1 + nodesFor(n / 2, known) + nodesFor(n - n / 2, known);
  known[n] = nodes;
  return nodes;
}

template <class Visit>
void SideTree::forEachLeafEntry(Visit visit) {
  for (const Node& node : nodes_) {
    if (node.axis >= 0) continue;
    const uint32_t count = node.end - node.begin;
    float* block = blocks_.data() + size_t(kBlockDims) * node.begin;
    for (uint32_t j = 0; j < count; ++j) visit(block, count, j, node.begin + j);
  }
}

uint32_t SideTree::cellOf(const TriangleKey& key) const {
  if (nodes_.empty()) return 0;
  uint32_t index = 0;
  while (nodes_[index].axis >= 0) {
    const Node& node = nodes_[index];
    index = key[node.axis] < node.split ? node.begin : node.end;
  }
  return index;
}

// The subtree over order[begin, end) into nodes_[index, index + nodesFor(end - begin)), in
// depth-first order: its left subtree right after it, then its right one. The two halves of a
// large subtree are built on both cores; the slots are set out beforehand, so the tree is the
// one a serial build makes.
void SideTree::build(const std::vector<TriangleKey>& keys, std::vector<uint32_t>& order,
                     uint32_t begin, uint32_t end, uint32_t index,
                     const std::unordered_map<uint32_t, uint32_t>& sizes) {
  if (end - begin <= kLeafSize) {
    nodes_[index] = {-1, 0.0f, begin, end};
    return;
  }
  TriangleKey lo = keys[order[begin]], hi = lo;
  for (uint32_t i = begin + 1; i < end; ++i)
    lo = lo.cwiseMin(keys[order[i]]), hi = hi.cwiseMax(keys[order[i]]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](uint32_t a, uint32_t b) { return keys[a][axis] < keys[b][axis]; });
  const float split = keys[order[mid]][axis];
  const uint32_t left_size = mid - begin;
  const uint32_t left = index + 1;
  const uint32_t right =
      left + (left_size <= kLeafSize ? 1 : sizes.at(left_size));  // nodesFor(left_size)
  nodes_[index] = {axis, split, left, right};
  auto buildLeft = [&] { build(keys, order, begin, mid, left, sizes); };
  auto buildRight = [&] { build(keys, order, mid, end, right, sizes); };
  if (end - begin > 65536)
    oneapi::tbb::parallel_invoke(buildLeft, buildRight);
  else
    buildLeft(), buildRight();
}

void SideTree::nearest(const TriangleKey& key, float radius, float side_radius, int k,
                       const std::function<bool(uint32_t)>& accept,
                       std::vector<SideNeighbour>& out) const {
  search(key, radius, side_radius, k, accept, out);
}

void SideTree::nearest(const TriangleKey& key, float radius, float side_radius, int k,
                       const std::vector<uint8_t>& accepted_frames,
                       std::vector<SideNeighbour>& out) const {
  const auto accept = [&](uint32_t frame) {
    return frame < accepted_frames.size() && accepted_frames[frame] != 0;
  };
  search(key, radius, side_radius, k, accept, out);
}

template <class Accept>
void SideTree::search(const TriangleKey& key, float radius, float side_radius, int k,
                      const Accept& accept, std::vector<SideNeighbour>& out) const {
  out.clear();
  if (nodes_.empty() || k <= 0) return;
  BoundedNearest best{out, size_t(k), radius * radius};
  const float side2 = side_radius * side_radius;
  // Depth-first, nearer child first. Each pending node carries the query's offset from its
  // cell along every split axis so far, whose squared sum bounds the distance to anything in
  // the cell (tighter than the last plane alone, which matters in six dimensions); its sides'
  // part bounds the sides' distance, and a cell beyond the side radius holds nothing we take.
  struct Pending {
    uint32_t node;
    float distance2;
    TriangleKey offset;
  };
  thread_local std::vector<Pending> stack;
  stack.clear();
  stack.push_back({0u, 0.0f, TriangleKey::Zero()});
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    if (pending.distance2 > best.worst()) continue;
    if (pending.offset.template head<kSideDims>().squaredNorm() > side2) continue;
    const Node& node = nodes_[pending.node];
    if (node.axis < 0) {
      // The leaf's distances in one pass over its coordinates, axis by axis (contiguous, so
      // the compiler vectorises it), the sides' part on the way; then the few within the
      // current k-th distance and the side radius are offered.
      const uint32_t count = node.end - node.begin;
      const float* block = blocks_.data() + size_t(kBlockDims) * node.begin;
      const float* frames = block + kKeyDims * count;
      float d2[kLeafSize], sides2[kLeafSize];
      for (uint32_t j = 0; j < count; ++j) d2[j] = 0.0f;
      for (int d = 0; d < kKeyDims; ++d) {
        if (d == kSideDims)
          for (uint32_t j = 0; j < count; ++j) sides2[j] = d2[j];
        const float* c = block + d * count;
        const float q = key[d];
        for (uint32_t j = 0; j < count; ++j) d2[j] += (c[j] - q) * (c[j] - q);
      }
      for (uint32_t j = 0; j < count; ++j)
        if (d2[j] <= best.worst() && sides2[j] <= side2 &&
            accept(std::bit_cast<uint32_t>(frames[j])))
          best.offer(node.begin + j, d2[j]);
      continue;
    }
    const float diff = key[node.axis] - node.split;
    const uint32_t near_child = diff < 0.0f ? node.begin : node.end;
    const uint32_t far_child = diff < 0.0f ? node.end : node.begin;
    Pending far{far_child, pending.distance2, pending.offset};
    far.distance2 += diff * diff - far.offset[node.axis] * far.offset[node.axis];
    far.offset[node.axis] = diff;
    stack.push_back(far);
    stack.push_back({near_child, pending.distance2, pending.offset});
  }
  best.finish();
}

}  // namespace umf::place
