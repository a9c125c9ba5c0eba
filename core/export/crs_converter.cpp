#include "export/crs_converter.h"

#include <Eigen/QR>
#include <cstdio>

namespace umf::exporter {
namespace {

using Basis = Eigen::Matrix<double, 10, 1>;

Basis basis(const Eigen::Vector3d& u) {
  Basis b;
  b << 1, u.x(), u.y(), u.z(), u.x() * u.x(), u.y() * u.y(), u.z() * u.z(), u.x() * u.y(),
      u.x() * u.z(), u.y() * u.z();
  return b;
}

}  // namespace

CrsConverter::CrsConverter(const io::EnuFrame& frame, CrsChoice choice)
    : frame_(frame), choice_(choice), zone_(io::utmZoneOf(frame.origin())) {}

Eigen::Vector3d CrsConverter::operator()(const Eigen::Vector3d& enu) const {
  if (choice_ == CrsChoice::LocalEnu) return enu;
  return io::toUtm(frame_.toGeodetic(enu), zone_);
}

void CrsConverter::convert(std::vector<Eigen::Vector3d>& points) const {
  if (choice_ == CrsChoice::LocalEnu || points.empty()) return;
  if (fitScan(points)) return;
  ++exact_scans_;
  for (auto& p : points) p = (*this)(p);
}

std::string CrsConverter::wkt() const {
  return choice_ == CrsChoice::Utm ? zone_.wkt() : localEnuWkt(frame_.origin());
}

std::string CrsConverter::name() const {
  return choice_ == CrsChoice::Utm ? "EPSG:" + std::to_string(zone_.epsg()) : "local ENU";
}

// Fits, checks and applies the quadratic; false (points untouched) when it is not accurate.
bool CrsConverter::fitScan(std::vector<Eigen::Vector3d>& points) const {
  Eigen::Vector3d lo = points.front(), hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const Eigen::Vector3d half = (0.5 * (hi - lo)).cwiseMax(Eigen::Vector3d::Constant(0.5));
  const Eigen::Vector3d at_centre = (*this)(centre);
  // Samples relative to the centre's value keep the fit's precision at the millimetre.
  Eigen::Matrix<double, 27, 10> A;
  Eigen::Matrix<double, 27, 3> b;
  int row = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k, ++row) {
        const Eigen::Vector3d u(i, j, k);
        A.row(row) = basis(u).transpose();
        b.row(row) = ((*this)(centre + half.cwiseProduct(u)) - at_centre).transpose();
      }
  const Eigen::Matrix<double, 10, 3> coefficients = A.colPivHouseholderQr().solve(b);
  auto fitted = [&](const Eigen::Vector3d& enu) -> Eigen::Vector3d {
    const Eigen::Vector3d u = (enu - centre).cwiseQuotient(half);
    return at_centre + coefficients.transpose() * basis(u);
  };
  for (int i = -1; i <= 1; i += 2)
    for (int j = -1; j <= 1; j += 2)
      for (int k = -1; k <= 1; k += 2) {
        const Eigen::Vector3d probe = centre + 0.5 * half.cwiseProduct(Eigen::Vector3d(i, j, k));
        if (((*this)(probe)-fitted(probe)).cwiseAbs().maxCoeff() > kFitTolerance) return false;
      }
  for (auto& p : points) p = fitted(p);
  return true;
}

std::string localEnuWkt(const io::Geodetic& origin) {
  char name[160];
  std::snprintf(name, sizeof name, "Local ENU at %.8f, %.8f, %.3f (WGS 84)", origin.lat_deg,
                origin.lon_deg, origin.alt_m);
  return std::string("LOCAL_CS[\"") + name +
         "\",LOCAL_DATUM[\"Local tangent plane\",0],UNIT[\"metre\",1],AXIS[\"East\",EAST],"
         "AXIS[\"North\",NORTH],AXIS[\"Up\",UP]]";
}

}  // namespace umf::exporter
