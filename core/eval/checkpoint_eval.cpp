#include "eval/checkpoint_eval.h"

#include <oneapi/tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <unordered_map>

namespace umf::eval {
namespace {

struct PlaneFit {
  bool ok = false;
  Eigen::Vector3d coefficients = Eigen::Vector3d::Zero();  ///< z = c0 + c1·x + c2·y
  std::vector<char> inlier;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + long(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// z = c0 + c1·x + c2·y over points relative to the checkpoint: first the points within 0.3 m
// of the median height (a car, a bush, a wall's foot are not the surface), then three rounds
// of least squares keeping residuals under max(3 RMS, 3 cm).
PlaneFit robustPlane(const std::vector<Eigen::Vector3d>& points, size_t min_points) {
  PlaneFit fit;
  std::vector<double> heights;
  for (const auto& p : points) heights.push_back(p.z());
  const double z0 = median(heights);
  fit.inlier.assign(points.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) fit.inlier[i] = std::abs(points[i].z() - z0) < 0.3;
  for (int round = 0; round < 3; ++round) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    size_t used = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      if (!fit.inlier[i]) continue;
      const Eigen::Vector3d row(1.0, points[i].x(), points[i].y());
      A += row * row.transpose(), b += row * points[i].z(), ++used;
    }
    if (used < min_points) return {};
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-9) return {};
    fit.coefficients = ldlt.solve(b);
    double sum = 0.0;
    auto residual = [&](const Eigen::Vector3d& p) {
      return p.z() - fit.coefficients.dot(Eigen::Vector3d(1.0, p.x(), p.y()));
    };
    for (size_t i = 0; i < points.size(); ++i)
      if (fit.inlier[i]) sum += residual(points[i]) * residual(points[i]);
    const double keep = std::max(3.0 * std::sqrt(sum / double(used)), 0.03);
    for (size_t i = 0; i < points.size(); ++i)
      fit.inlier[i] = std::abs(residual(points[i])) < (round == 0 ? 0.3 : keep);
  }
  fit.ok = true;
  return fit;
}

// The k-th smallest value (0-based), k clamped to the values.
double kthSmallest(std::vector<double>& values, size_t k) {
  k = std::min(values.size() - 1, k);
  std::nth_element(values.begin(), values.begin() + long(k), values.end());
  return values[k];
}

// The corner of a right-angled roof in its points (horizontal, relative to the checkpoint): of
// all orientations and quadrants, the quarter-plane bounded by the points' (outliers + 1)-th
// smallest coordinates that covers the least of the disk around the checkpoint. A wrong
// orientation leaves an empty wedge inside the quarter-plane; the right one fits the two roof
// edges.
bool roofCorner(const std::vector<Eigen::Vector2d>& roof, double radius, size_t outliers,
                Eigen::Vector2d& corner) {
  if (roof.size() < 50) return false;
  constexpr double kCellM = 0.1;
  std::vector<Eigen::Vector2d> disk;
  for (double x = -radius; x <= radius; x += kCellM)
    for (double y = -radius; y <= radius; y += kCellM)
      if (x * x + y * y <= radius * radius) disk.emplace_back(x, y);
  double best_area = std::numeric_limits<double>::infinity();
  std::vector<double> u(roof.size()), v(roof.size());
  for (double deg = 0.0; deg < 90.0; deg += 0.5) {
    const double t = deg * M_PI / 180.0;
    const Eigen::Vector2d eu(std::cos(t), std::sin(t)), ev(-std::sin(t), std::cos(t));
    for (int su : {-1, 1})
      for (int sv : {-1, 1}) {
        for (size_t i = 0; i < roof.size(); ++i)
          u[i] = su * roof[i].dot(eu), v[i] = sv * roof[i].dot(ev);
        const double a = kthSmallest(u, outliers), b = kthSmallest(v, outliers);
        size_t inside = 0;
        for (const auto& c : disk) inside += (su * c.dot(eu) >= a && sv * c.dot(ev) >= b);
        if (double(inside) < best_area) {
          best_area = double(inside);
          corner = su * a * eu + sv * b * ev;
        }
      }
  }
  return std::isfinite(best_area);
}

void groundResidual(const std::vector<Eigen::Vector3d>& nearby, const CheckpointConfig& c,
                    CheckpointResidual& r) {
  std::vector<Eigen::Vector3d> disk;
  for (const auto& p : nearby)
    if (p.head<2>().norm() <= c.ground_radius_m) disk.push_back(p);
  const auto plane = robustPlane(disk, c.min_points);
  r.points = disk.size();
  r.covered = plane.ok;
  if (plane.ok) r.dz_m = plane.coefficients[0];
}

void cornerResidual(const std::vector<Eigen::Vector3d>& nearby, const CheckpointConfig& c,
                    CheckpointResidual& r) {
  // The roof: points near the corner's height (walls and ground below are left out).
  std::vector<Eigen::Vector3d> roof;
  for (const auto& p : nearby)
    if (std::abs(p.z()) < 0.5) roof.push_back(p);
  const auto plane = robustPlane(roof, c.min_points);
  r.points = roof.size();
  r.covered = plane.ok;
  if (!plane.ok) return;
  r.dz_m = plane.coefficients[0];
  std::vector<Eigen::Vector2d> roof_xy;
  for (size_t i = 0; i < roof.size(); ++i)
    if (plane.inlier[i]) roof_xy.push_back(roof[i].head<2>());
  // Each edge is where the roof's points stop, past the few points beyond it that a
  // misregistered scan or a stray return puts there. The corner counts only where it does not
  // depend on how many such points are passed over (2 or 6: within 5 cm); elsewhere the
  // horizontal error is left unassessed rather than guessed. More than 1.5 m away it is
  // another corner or clutter, not this one.
  Eigen::Vector2d corner = Eigen::Vector2d::Zero(), tight = corner, loose = corner;
  if (roofCorner(roof_xy, c.corner_radius_m, 3, corner) &&
      roofCorner(roof_xy, c.corner_radius_m, 2, tight) &&
      roofCorner(roof_xy, c.corner_radius_m, 6, loose) && (tight - loose).norm() < 0.05 &&
      corner.norm() < 1.5)
    r.horizontal = true, r.dxy = corner;
}

int64_t cellKey(double x, double y, double cell) {
  return (int64_t(std::floor(x / cell)) << 32) ^ (int64_t(std::floor(y / cell)) & 0xffffffff);
}

// A map point near a checkpoint: within its search disk and vertical window.
struct NearbyPoint {
  uint32_t checkpoint;
  Eigen::Vector3d p;  ///< project ENU
};

// The points of one scan, placed by `T`, near each checkpoint (each in every 2-D cell its disk
// touches, `by_cell`), in the scan's point order.
std::vector<NearbyPoint> pointsNearCheckpoints(
    const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3d& T,
    const std::unordered_map<int64_t, std::vector<uint32_t>>& by_cell, double cell,
    const std::vector<Eigen::Vector3d>& enu, const std::vector<io::Checkpoint>& checkpoints,
    const CheckpointConfig& config) {
  std::vector<NearbyPoint> out;
  for (const auto& body : points) {
    if (body.squaredNorm() < 1.0) continue;  // the platform itself
    const Eigen::Vector3d p = T * body.cast<double>();
    const auto hit = by_cell.find(cellKey(p.x(), p.y(), cell));
    if (hit == by_cell.end()) continue;
    for (uint32_t k : hit->second) {
      const Eigen::Vector3d d = p - enu[k];
      const bool ground = checkpoints[k].kind == io::CheckpointKind::Ground;
      const double radius = ground ? config.ground_radius_m : config.corner_radius_m;
      if (d.head<2>().squaredNorm() <= radius * radius &&
          std::abs(d.z()) <= config.vertical_window_m)
        out.push_back({k, p});
    }
  }
  return out;
}

}  // namespace

CheckpointResidual checkpointResidual(const io::Checkpoint& checkpoint, const Eigen::Vector3d& enu,
                                      const std::vector<Eigen::Vector3d>& nearby,
                                      const CheckpointConfig& config) {
  CheckpointResidual r;
  r.id = checkpoint.id, r.kind = checkpoint.kind, r.enu = enu;
  r.sigma_h_m = checkpoint.sigma_h_m, r.sigma_v_m = checkpoint.sigma_v_m;
  std::vector<Eigen::Vector3d> relative;
  relative.reserve(nearby.size());
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& p : nearby) {
    relative.push_back(p - enu);
    nearest = std::min(nearest, relative.back().norm());
  }
  r.surface_distance_m = std::isfinite(nearest) ? nearest : 0.0;
  if (checkpoint.kind == io::CheckpointKind::Ground)
    groundResidual(relative, config, r);
  else
    cornerResidual(relative, config, r);
  return r;
}

AccuracyFigures accuracyFigures(const std::vector<CheckpointResidual>& residuals) {
  AccuracyFigures f;
  double dz2 = 0.0, sv2 = 0.0, dx2 = 0.0, dy2 = 0.0, sh2 = 0.0;
  for (const auto& r : residuals) {
    if (!r.covered) continue;
    ++f.count_v, f.mean_dz_m += r.dz_m, dz2 += r.dz_m * r.dz_m, sv2 += r.sigma_v_m * r.sigma_v_m;
    if (!r.horizontal) continue;
    ++f.count_h, f.mean_dxy += r.dxy;
    dx2 += r.dxy.x() * r.dxy.x(), dy2 += r.dxy.y() * r.dxy.y();
    sh2 += 2.0 * r.sigma_h_m * r.sigma_h_m;  // σ_h per axis: the radial RMSE is √2 σ_h
  }
  if (f.count_v > 0) {
    const double n = double(f.count_v);
    f.mean_dz_m /= n;
    f.rmse_v_data_m = std::sqrt(dz2 / n), f.rmse_v_checkpoints_m = std::sqrt(sv2 / n);
    f.rmse_v_m = std::hypot(f.rmse_v_data_m, f.rmse_v_checkpoints_m);
  }
  if (f.count_h > 0) {
    const double n = double(f.count_h);
    f.mean_dxy /= n;
    f.rmse_x_m = std::sqrt(dx2 / n), f.rmse_y_m = std::sqrt(dy2 / n);
    f.rmse_h_data_m = std::hypot(f.rmse_x_m, f.rmse_y_m);
    f.rmse_h_checkpoints_m = std::sqrt(sh2 / n);
    f.rmse_h_m = std::hypot(f.rmse_h_data_m, f.rmse_h_checkpoints_m);
  }
  if (f.count_v > 0 && f.count_h > 0) f.rmse_3d_m = std::hypot(f.rmse_h_m, f.rmse_v_m);
  return f;
}

Expected<CheckpointReport> evaluateCheckpoints(const std::vector<io::Session>& sessions,
                                               const std::vector<Trajectory>& poses_enu,
                                               const std::vector<io::Checkpoint>& checkpoints,
                                               const io::EnuFrame& frame,
                                               const CheckpointConfig& config,
                                               ProgressSink& progress) {
  if (poses_enu.size() != sessions.size())
    return fail(ErrorCode::InvalidArgument, "one trajectory per session is needed");
  std::vector<Eigen::Vector3d> enu;
  for (const auto& c : checkpoints) enu.push_back(frame.toEnu(c.position));
  // Checkpoints by 2-D cell, each in every cell its search disk touches.
  const double cell = std::max(config.ground_radius_m, config.corner_radius_m);
  std::unordered_map<int64_t, std::vector<uint32_t>> by_cell;
  for (uint32_t k = 0; k < enu.size(); ++k)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        by_cell[cellKey(enu[k].x() + dx * cell, enu[k].y() + dy * cell, cell)].push_back(k);
  // The scans to read, in session and scan order.
  std::vector<std::pair<size_t, size_t>> scans;
  const size_t stride = size_t(std::max(1, config.scan_stride));
  for (size_t s = 0; s < sessions.size(); ++s) {
    const size_t n = std::min(sessions[s].scan_paths.size(), poses_enu[s].size());
    for (size_t i = 0; i < n; i += stride)
      if (!sessions[s].scan_paths[i].empty()) scans.emplace_back(s, i);
  }
  // Scans are read and searched on all cores a batch at a time; their hits are then taken in
  // scan order, so that the reservoirs are those of one pass in that order. Reservoir samples:
  // every point near a checkpoint has the same chance to be kept, whatever the session or scan
  // it comes from.
  std::vector<std::vector<Eigen::Vector3d>> nearby(enu.size());
  std::vector<uint64_t> seen(enu.size(), 0);
  std::mt19937_64 rng(20231);
  constexpr size_t kBatch = 32;
  std::vector<Expected<std::vector<NearbyPoint>>> batch(kBatch);
  for (size_t first = 0; first < scans.size(); first += kBatch) {
    if (progress.cancelled()) return fail(ErrorCode::Cancelled, "checkpoint evaluation cancelled");
    const size_t count = std::min(kBatch, scans.size() - first);
    oneapi::tbb::parallel_for(size_t(0), count, [&](size_t b) {
      const auto [s, i] = scans[first + b];
      auto scan = io::loadScan(sessions[s], i);
      if (!scan)
        batch[b] = tl::unexpected(scan.error());
      else
        batch[b] = pointsNearCheckpoints(scan->points, poses_enu[s][i].T_world_body, by_cell, cell,
                                         enu, checkpoints, config);
    });
    for (size_t b = 0; b < count; ++b) {
      if (!batch[b]) return tl::unexpected(batch[b].error());
      for (const NearbyPoint& hit : *batch[b]) {
        const uint64_t index = seen[hit.checkpoint]++;
        auto& kept = nearby[hit.checkpoint];
        if (kept.size() < config.max_points)
          kept.push_back(hit.p);
        else if (const uint64_t j = rng() % (index + 1); j < config.max_points)
          kept[j] = hit.p;
      }
    }
    const size_t done = first + count;
    progress.report(double(done) / double(scans.size()),
                    "checkpoints: " + sessions[scans[done - 1].first].info.name);
  }
  CheckpointReport report;
  for (size_t k = 0; k < checkpoints.size(); ++k)
    report.residuals.push_back(checkpointResidual(checkpoints[k], enu[k], nearby[k], config));
  report.figures = accuracyFigures(report.residuals);
  size_t missed = 0;
  for (const auto& r : report.residuals) missed += r.covered ? 0 : 1;
  char text[200];
  if (report.figures.count_v < config.min_count) {
    std::snprintf(text, sizeof text,
                  "%zu checkpoints with a map surface: fewer than the %zu that ASPRS Edition 2 "
                  "requires for an accuracy statement",
                  report.figures.count_v, config.min_count);
    report.warnings.push_back({"checkpoints_too_few", double(report.figures.count_v), text});
  }
  if (missed > 0) {
    std::snprintf(text, sizeof text, "%zu of %zu checkpoints have too few map points around them",
                  missed, checkpoints.size());
    report.warnings.push_back({"checkpoints_uncovered", double(missed), text});
  }
  return report;
}

}  // namespace umf::eval
