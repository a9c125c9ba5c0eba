#pragma once
// Project-ENU points to the output CRS: UTM (the zone of the project origin) or the local ENU
// frame itself. UTM goes through GeographicLib (ENU -> geodetic -> transverse Mercator), about
// a microsecond a point; a scan spans at most a few hundred metres, over which the map is
// smooth, so each scan gets a quadratic fitted to exact conversions on a 3×3×3 grid over its
// bounding box, checked at eight more points, and the exact path when the check fails.
#include <string>
#include <vector>

#include "io/geo.h"

namespace umf::exporter {

enum class CrsChoice { Utm, LocalEnu };

class CrsConverter {
 public:
  /// Largest error the per-scan quadratic may have against the exact conversion: a tenth of
  /// the LAS millimetre quantum.
  static constexpr double kFitTolerance = 1e-4;

  CrsConverter(const io::EnuFrame& frame, CrsChoice choice);
  /// One point, exactly.
  Eigen::Vector3d operator()(const Eigen::Vector3d& enu) const;
  /// A whole scan's ENU points in place (fitted when the fit is accurate enough).
  void convert(std::vector<Eigen::Vector3d>& points) const;
  std::string wkt() const;
  std::string name() const;
  /// Scans converted point by point because their quadratic failed the check.
  size_t exactScans() const { return exact_scans_; }

 private:
  bool fitScan(std::vector<Eigen::Vector3d>& points) const;

  const io::EnuFrame& frame_;
  CrsChoice choice_;
  io::UtmZone zone_;
  mutable size_t exact_scans_ = 0;
};

/// OGC WKT of the local ENU frame (a local engineering CRS named after its origin).
std::string localEnuWkt(const io::Geodetic& origin);

}  // namespace umf::exporter
