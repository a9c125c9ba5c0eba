#pragma once
// The engine's one point-cloud type: structure of arrays, float positions in a local metric
// frame (body, odometry or project ENU; never raw UTM, where float loses millimetres).
// Optional attributes are either empty or exactly as long as `points`.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace umf {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> intensity;      ///< reflectance, 0..255 for Livox-like sensors
  std::vector<uint32_t> rgb;         ///< packed 0x00RRGGBB
  std::vector<uint16_t> session_id;  ///< LAS point source id, set in merged maps
  std::vector<double> time_s;        ///< per-point acquisition time, seconds

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool hasIntensity() const { return !intensity.empty(); }
  bool hasRgb() const { return !rgb.empty(); }
  bool hasSession() const { return !session_id.empty(); }
  bool hasTime() const { return !time_s.empty(); }

  void reserve(size_t n);
  void clear();
  /// Appends `other`; attributes absent on either side are filled with zeros.
  void append(const PointCloud& other);
  /// True when every present attribute has exactly one value per point.
  bool consistent() const;
  /// Axis-aligned bounds; both zero for an empty cloud.
  void bounds(Eigen::Vector3f& min_corner, Eigen::Vector3f& max_corner) const;
};

}  // namespace umf
