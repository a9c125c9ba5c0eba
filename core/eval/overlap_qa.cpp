#include "eval/overlap_qa.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <unordered_map>

#include "place/voxel_grid.h"

namespace umf::eval {
namespace {

constexpr float kNoValue = std::numeric_limits<float>::quiet_NaN();

struct Grid {
  double x0 = 0.0, y0 = 0.0, cell = 1.0;
  int width = 0, height = 0;
  bool cellOf(const Eigen::Vector3f& p, int& col, int& row) const {
    col = int(std::floor((p.x() - x0) / cell));
    row = int(std::floor((p.y() - y0) / cell));
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  size_t index(int col, int row) const { return size_t(row) * size_t(width) + size_t(col); }
};

// DSM: per cell the mean height of the points within `top_band` of the highest one.
std::vector<float> dsm(const PointCloud& cloud, const Grid& grid, const OverlapConfig& c) {
  const size_t cells = size_t(grid.width) * size_t(grid.height);
  std::vector<float> top(cells, -std::numeric_limits<float>::infinity());
  int col = 0, row = 0;
  for (const auto& p : cloud.points)
    if (grid.cellOf(p, col, row))
      top[grid.index(col, row)] = std::max(top[grid.index(col, row)], p.z());
  std::vector<float> sum(cells, 0.f);
  std::vector<uint16_t> count(cells, 0);
  for (const auto& p : cloud.points) {
    if (!grid.cellOf(p, col, row)) continue;
    const size_t i = grid.index(col, row);
    if (p.z() >= top[i] - float(c.top_band_m) && count[i] < 65535) sum[i] += p.z(), ++count[i];
  }
  std::vector<float> height(cells, kNoValue);
  for (size_t i = 0; i < cells; ++i)
    if (count[i] >= c.min_points_cell) height[i] = sum[i] / float(count[i]);
  return height;
}

struct Moments {
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
};

using VoxelMoments = std::unordered_map<place::VoxelKey, Moments>;

VoxelMoments voxelMoments(const PointCloud& cloud, double voxel_m) {
  VoxelMoments voxels;
  for (const auto& p : cloud.points) {
    auto& m = voxels[place::voxelKey(place::voxelIndex(p, float(voxel_m)))];
    const Eigen::Vector3d q = p.cast<double>();
    ++m.n, m.sum += q, m.outer += q * q.transpose();
  }
  return voxels;
}

// Centroid and unit normal when the voxel's points are planar.
bool planeOf(const Moments& m, const OverlapConfig& c, Eigen::Vector3d& centre,
             Eigen::Vector3d& normal) {
  if (m.n < c.min_points_plane) return false;
  centre = m.sum / m.n;
  const Eigen::Matrix3d cov = m.outer / m.n - centre * centre.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (std::sqrt(std::max(0.0, eig.eigenvalues()(0))) > c.planarity_m) return false;
  normal = eig.eigenvectors().col(0);
  return true;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, size_t(q * double(values.size())));
  std::nth_element(values.begin(), values.begin() + long(k), values.end());
  return values[k];
}

void planeSeparation(const VoxelMoments& a, const VoxelMoments& b, const OverlapConfig& c,
                     PairOverlap& out) {
  const double cos_min = std::cos(c.normal_agree_deg * M_PI / 180.0);
  std::vector<double> separations;
  for (const auto& [key, ma] : a) {
    const auto it = b.find(key);
    if (it == b.end()) continue;
    Eigen::Vector3d ca, na, cb, nb;
    if (!planeOf(ma, c, ca, na) || !planeOf(it->second, c, cb, nb)) continue;
    if (std::abs(na.dot(nb)) < cos_min) continue;
    const Eigen::Vector3d n = (na + (na.dot(nb) < 0 ? -1.0 : 1.0) * nb).normalized();
    separations.push_back(std::abs(n.dot(ca - cb)));
  }
  out.plane_pairs = separations.size();
  if (separations.empty()) return;
  double sum = 0.0;
  for (double s : separations) sum += s;
  out.separation_mean_m = sum / double(separations.size());
  out.separation_p95_m = percentile(separations, 0.95);
}

// The difference cropped to the cells both cover, its statistics and flagged regions.
void differenceRaster(const std::vector<float>& ha, const std::vector<float>& hb, const Grid& grid,
                      const OverlapConfig& c, PairOverlap& out) {
  int c0 = grid.width, c1 = -1, r0 = grid.height, r1 = -1;
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col) {
      const size_t i = grid.index(col, row);
      if (std::isnan(ha[i]) || std::isnan(hb[i])) continue;
      c0 = std::min(c0, col), c1 = std::max(c1, col), r0 = std::min(r0, row),
      r1 = std::max(r1, row);
    }
  if (c1 < 0) return;
  auto& r = out.raster;
  r.width = c1 - c0 + 1, r.height = r1 - r0 + 1, r.cell_m = grid.cell;
  r.x0 = grid.x0 + c0 * grid.cell, r.y0 = grid.y0 + r0 * grid.cell;
  r.dz.assign(size_t(r.width) * size_t(r.height), kNoValue);
  std::vector<double> abs_dz;
  double sum = 0.0;
  cv::Mat flagged(r.height, r.width, CV_8U, cv::Scalar(0));
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const size_t i = grid.index(col + c0, row + r0);
      if (std::isnan(ha[i]) || std::isnan(hb[i])) continue;
      const float d = ha[i] - hb[i];
      r.dz[size_t(row) * size_t(r.width) + size_t(col)] = d;
      sum += d, abs_dz.push_back(std::abs(d));
      if (std::abs(d) > c.tolerance_m) flagged.at<uint8_t>(row, col) = 255;
    }
  out.overlap_area_m2 = double(abs_dz.size()) * grid.cell * grid.cell;
  out.dz_mean_m = sum / double(abs_dz.size());
  out.dz_abs_p95_m = percentile(abs_dz, 0.95);

  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(flagged, labels, stats, centroids, 8, CV_32S);
  std::vector<FlaggedRegion> regions(size_t(std::max(0, n - 1)));
  std::vector<int> counts(regions.size(), 0);
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const int label = labels.at<int>(row, col);
      if (label == 0) continue;
      auto& region = regions[size_t(label - 1)];
      const float d = r.at(col, row);
      region.mean_dz_m += d, ++counts[size_t(label - 1)];
      region.max_abs_dz_m = std::max(region.max_abs_dz_m, double(std::abs(d)));
    }
  for (size_t k = 0; k < regions.size(); ++k) {
    if (counts[k] < c.min_region_cells) continue;
    auto region = regions[k];
    region.mean_dz_m /= counts[k];
    region.area_m2 = counts[k] * grid.cell * grid.cell;
    region.centre = {r.x0 + (centroids.at<double>(int(k + 1), 0) + 0.5) * grid.cell,
                     r.y0 + (centroids.at<double>(int(k + 1), 1) + 0.5) * grid.cell};
    out.flagged.push_back(region);
  }
  std::sort(out.flagged.begin(), out.flagged.end(),
            [](const auto& x, const auto& y) { return x.area_m2 > y.area_m2; });
}

}  // namespace

float DifferenceRaster::sample(double x, double y) const {
  const int col = int(std::floor((x - x0) / cell_m)), row = int(std::floor((y - y0) / cell_m));
  if (col < 0 || row < 0 || col >= width || row >= height) return kNoValue;
  return at(col, row);
}

std::vector<PairOverlap> overlapQa(const std::vector<PointCloud>& sessions,
                                   const OverlapConfig& c) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const auto& cloud : sessions)
    for (const auto& p : cloud.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  std::vector<PairOverlap> pairs;
  if (lo.x() > hi.x()) return pairs;
  Grid grid;
  grid.cell = c.cell_m, grid.x0 = std::floor(lo.x()), grid.y0 = std::floor(lo.y());
  grid.width = int(std::ceil((hi.x() - grid.x0) / c.cell_m)) + 1;
  grid.height = int(std::ceil((hi.y() - grid.y0) / c.cell_m)) + 1;
  std::vector<std::vector<float>> heights;
  std::vector<VoxelMoments> voxels;
  std::vector<double> covered_m2;
  for (const auto& cloud : sessions) {
    heights.push_back(dsm(cloud, grid, c));
    voxels.push_back(voxelMoments(cloud, c.plane_voxel_m));
    const auto& h = heights.back();
    const auto cells = std::count_if(h.begin(), h.end(), [](float z) { return !std::isnan(z); });
    covered_m2.push_back(double(cells) * grid.cell * grid.cell);
  }
  for (size_t a = 0; a < sessions.size(); ++a)
    for (size_t b = a + 1; b < sessions.size(); ++b) {
      PairOverlap pair;
      pair.session_a = int(a), pair.session_b = int(b);
      pair.area_a_m2 = covered_m2[a], pair.area_b_m2 = covered_m2[b];
      differenceRaster(heights[a], heights[b], grid, c, pair);
      if (pair.overlap_area_m2 <= 0.0) continue;
      planeSeparation(voxels[a], voxels[b], c, pair);
      pairs.push_back(std::move(pair));
    }
  return pairs;
}

std::vector<uint8_t> colourizeDifference(const DifferenceRaster& r, double range_m) {
  if (r.width == 0 || r.height == 0) return {};
  // Blue (A below B) through white to red (A above B).
  cv::Mat lut(256, 1, CV_8UC3);
  for (int i = 0; i < 256; ++i) {
    const double t = (i - 127.5) / 127.5;  // -1 .. 1
    const auto fade = uint8_t(255.0 * (1.0 - std::abs(t)));
    lut.at<cv::Vec3b>(i) = t < 0 ? cv::Vec3b(255, fade, fade) : cv::Vec3b(fade, fade, 255);
  }
  cv::Mat index(r.height, r.width, CV_8U);
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const float d = r.at(col, row);
      const double t = std::isnan(d) ? 0.0 : std::clamp(double(d) / range_m, -1.0, 1.0);
      index.at<uint8_t>(r.height - 1 - row, col) = uint8_t(std::lround(127.5 + 127.5 * t));
    }
  cv::Mat bgr;
  cv::applyColorMap(index, bgr, lut);
  std::vector<uint8_t> rgb(size_t(r.width) * size_t(r.height) * 3);
  for (int row = 0; row < r.height; ++row)
    for (int col = 0; col < r.width; ++col) {
      const bool empty = std::isnan(r.at(col, r.height - 1 - row));
      const cv::Vec3b px = empty ? cv::Vec3b(60, 60, 60) : bgr.at<cv::Vec3b>(row, col);
      uint8_t* out = &rgb[(size_t(row) * size_t(r.width) + size_t(col)) * 3];
      out[0] = px[2], out[1] = px[1], out[2] = px[0];
    }
  return rgb;
}

std::string overlapCsv(const std::vector<PairOverlap>& pairs,
                       const std::vector<std::string>& names) {
  std::ostringstream csv;
  csv << "session_a,session_b,overlap_area_m2,plane_pairs,separation_mean_m,separation_p95_m,"
         "dz_mean_m,dz_abs_p95_m,flagged_regions,flagged_area_m2\n";
  csv << std::fixed;
  for (const auto& p : pairs) {
    double flagged_area = 0.0;
    for (const auto& f : p.flagged) flagged_area += f.area_m2;
    auto name = [&](int i) {
      return size_t(i) < names.size() ? names[size_t(i)] : std::to_string(i);
    };
    csv << name(p.session_a) << ',' << name(p.session_b) << ',' << std::setprecision(1)
        << p.overlap_area_m2 << ',' << p.plane_pairs << ',' << std::setprecision(4)
        << p.separation_mean_m << ',' << p.separation_p95_m << ',' << p.dz_mean_m << ','
        << p.dz_abs_p95_m << ',' << p.flagged.size() << ',' << std::setprecision(1) << flagged_area
        << '\n';
  }
  return csv.str();
}

}  // namespace umf::eval
