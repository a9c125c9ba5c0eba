#include "place/point_tree.h"

#include <algorithm>
#include <numeric>

namespace umf::place {
namespace {

constexpr uint32_t kLeafSize = 8;

}  // namespace

PointTree::PointTree(const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) return;
  original_.resize(points.size());
  std::iota(original_.begin(), original_.end(), 0u);
  nodes_.reserve(2 * points.size() / kLeafSize + 2);
  build(points, 0, uint32_t(points.size()));
  // The points in leaf order: a leaf's scan reads contiguous memory.
  points_.reserve(points.size());
  for (uint32_t i : original_) points_.push_back(points[i]);
}

uint32_t PointTree::build(const std::vector<Eigen::Vector3f>& points, uint32_t begin,
                          uint32_t end) {
  const auto index = uint32_t(nodes_.size());
  nodes_.push_back({-1, 0.0f, begin, end});
  if (end - begin <= kLeafSize) return index;
  Eigen::Vector3f lo = points[original_[begin]], hi = lo;
  for (uint32_t i = begin + 1; i < end; ++i)
    lo = lo.cwiseMin(points[original_[i]]), hi = hi.cwiseMax(points[original_[i]]);
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(original_.begin() + begin, original_.begin() + mid, original_.begin() + end,
                   [&](uint32_t a, uint32_t b) { return points[a][axis] < points[b][axis]; });
  const float split = points[original_[mid]][axis];
  const uint32_t left = build(points, begin, mid);
  const uint32_t right = build(points, mid, end);
  nodes_[index] = {axis, split, left, right};
  return index;
}

int PointTree::nearest(const Eigen::Vector3f& p, float max_distance2, float& distance2) const {
  if (nodes_.empty()) return -1;
  // Depth-first, nearer child first; each pending node carries the query's offset from its
  // cell along each axis, whose squared sum bounds the distance to anything in the cell.
  struct Pending {
    uint32_t node;
    float distance2;
    Eigen::Vector3f offset;
  };
  Pending stack[64];  // depth ≤ log2(n / leaf) + 1 per level pushed: far below 64
  int top = 0;
  stack[top++] = {0u, 0.0f, Eigen::Vector3f::Zero()};
  float best2 = max_distance2;
  int best = -1;
  while (top > 0) {
    const Pending pending = stack[--top];
    if (pending.distance2 > best2) continue;
    const Node& node = nodes_[pending.node];
    if (node.axis < 0) {
      for (uint32_t i = node.begin; i < node.end; ++i) {
        const float d2 = (points_[i] - p).squaredNorm();
        if (d2 <= best2) best2 = d2, best = int(i);
      }
      continue;
    }
    const float diff = p[node.axis] - node.split;
    const uint32_t near_child = diff < 0.0f ? node.begin : node.end;
    const uint32_t far_child = diff < 0.0f ? node.end : node.begin;
    Pending far{far_child, pending.distance2, pending.offset};
    far.distance2 += diff * diff - far.offset[node.axis] * far.offset[node.axis];
    far.offset[node.axis] = diff;
    if (far.distance2 <= best2) stack[top++] = far;
    stack[top++] = {near_child, pending.distance2, pending.offset};
  }
  if (best < 0) return -1;
  distance2 = best2;
  return int(original_[size_t(best)]);
}

}  // namespace umf::place
