#include "common/point_cloud.h"

#include <algorithm>

namespace umf {
namespace {

template <class T>
void appendAttribute(std::vector<T>& mine, size_t my_size, const std::vector<T>& theirs,
                     size_t their_size) {
  if (mine.empty() && theirs.empty()) return;
  mine.resize(my_size, T{});
  if (theirs.empty())
    mine.resize(my_size + their_size, T{});
  else
    mine.insert(mine.end(), theirs.begin(), theirs.end());
}

template <class T>
bool sized(const std::vector<T>& attribute, size_t n) {
  return attribute.empty() || attribute.size() == n;
}

}  // namespace

void PointCloud::reserve(size_t n) {
  points.reserve(n);
}

void PointCloud::clear() {
  *this = PointCloud{};
}

void PointCloud::append(const PointCloud& other) {
  const size_t n = size();
  const size_t m = other.size();
  appendAttribute(intensity, n, other.intensity, m);
  appendAttribute(rgb, n, other.rgb, m);
  appendAttribute(session_id, n, other.session_id, m);
  appendAttribute(time_s, n, other.time_s, m);
  points.insert(points.end(), other.points.begin(), other.points.end());
}

bool PointCloud::consistent() const {
  const size_t n = size();
  return sized(intensity, n) && sized(rgb, n) && sized(session_id, n) && sized(time_s, n);
}

void PointCloud::bounds(Eigen::Vector3f& min_corner, Eigen::Vector3f& max_corner) const {
  if (points.empty()) {
    min_corner.setZero();
    max_corner.setZero();
    return;
  }
  min_corner = max_corner = points.front();
  for (const auto& p : points) {
    min_corner = min_corner.cwiseMin(p);
    max_corner = max_corner.cwiseMax(p);
  }
}

}  // namespace umf
