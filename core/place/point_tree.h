#pragma once
// A static 3-D k-d tree for the nearest point, the ICP's correspondence search. Exact (the
// same neighbour as a brute-force search, ties aside), built once per target submap, queried
// from many threads at once without locks or allocations.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace umf::place {

class PointTree {
 public:
  PointTree() = default;
  explicit PointTree(const std::vector<Eigen::Vector3f>& points);

  /// Index (into the points given) of the nearest point within sqrt(max_distance2) of `p`,
  /// or -1 when there is none; `distance2` receives its squared distance.
  int nearest(const Eigen::Vector3f& p, float max_distance2, float& distance2) const;
  size_t size() const { return points_.size(); }

 private:
  struct Node {
    int axis = -1;  ///< split axis; -1 for a leaf
    float split = 0.0f;
    uint32_t begin = 0, end = 0;  ///< leaf: point range; inner: children indices
  };
  uint32_t build(const std::vector<Eigen::Vector3f>& points, uint32_t begin, uint32_t end);

  std::vector<Eigen::Vector3f> points_;  ///< in leaf order
  std::vector<uint32_t> original_;       ///< points_[i] is the given points[original_[i]]
  std::vector<Node> nodes_;
};

}  // namespace umf::place
