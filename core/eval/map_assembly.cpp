#include "eval/map_assembly.h"

#include "place/voxel_grid.h"

namespace umf::eval {

Expected<ScanCache> loadScanCache(const std::vector<io::Session>& sessions, int stride,
                                  double min_range_m, ProgressSink& progress) {
  ScanCache cache;
  size_t total = 0, done = 0;
  for (const auto& s : sessions) total += s.poses.size() / size_t(std::max(1, stride));
  const float min_r2 = float(min_range_m * min_range_m);
  for (const auto& s : sessions) {
    cache.scan_index.emplace_back();
    cache.points.emplace_back();
    for (size_t i = 0; i < s.poses.size(); i += size_t(std::max(1, stride))) {
      if (i >= s.scan_paths.size() || s.scan_paths[i].empty()) continue;
      auto scan = io::loadScan(s, i);
      if (!scan) return tl::unexpected(scan.error());
      std::vector<Eigen::Vector3f> pts;
      pts.reserve(scan->points.size());
      for (const auto& p : scan->points)
        if (p.squaredNorm() >= min_r2) pts.push_back(p);
      cache.scan_index.back().push_back(i);
      cache.points.back().push_back(std::move(pts));
      if (++done % 50 == 0)
        progress.report(double(done) / double(std::max<size_t>(1, total)), "loading scans");
      if (progress.cancelled()) return fail(ErrorCode::Cancelled, "cancelled");
    }
  }
  return cache;
}

std::vector<Eigen::Vector3f> assembleMap(const ScanCache& cache,
                                         const std::vector<Trajectory>& poses,
                                         const Eigen::Isometry3d& T_out_world, double voxel_m) {
  place::VoxelAccumulator grid{float(voxel_m)};
  for (size_t s = 0; s < cache.points.size() && s < poses.size(); ++s)
    for (size_t k = 0; k < cache.points[s].size(); ++k) {
      const Eigen::Isometry3f T =
          (T_out_world * poses[s][cache.scan_index[s][k]].T_world_body).cast<float>();
      for (const auto& p : cache.points[s][k]) grid.add(T * p);
    }
  return grid.centroids();
}

}  // namespace umf::eval
