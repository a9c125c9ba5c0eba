#include "eval/trajectory_eval.h"

#include <cmath>

#include "common/rigid_align.h"

namespace umf::eval {

TrajectoryError trajectoryError(const std::vector<Trajectory>& estimate,
                                const std::vector<Trajectory>& truth, double segment_m) {
  TrajectoryError out;
  std::vector<Eigen::Vector3d> src, dst;
  double sum = 0.0, rpe_sum = 0.0;
  size_t rpe_n = 0;
  for (size_t s = 0; s < estimate.size() && s < truth.size(); ++s) {
    const size_t n = std::min(estimate[s].size(), truth[s].size());
    std::vector<double> path(n, 0.0);
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d e = estimate[s][i].T_world_body.translation();
      const Eigen::Vector3d t = truth[s][i].T_world_body.translation();
      src.push_back(e), dst.push_back(t);
      const double d = (e - t).norm();
      sum += d * d, out.ate_max_m = std::max(out.ate_max_m, d);
      if (i) path[i] = path[i - 1] + (t - truth[s][i - 1].T_world_body.translation()).norm();
    }
    for (size_t i = 0, j = 0; i < n; ++i) {
      while (j < n && path[j] - path[i] < segment_m) ++j;
      if (j >= n) break;
      const Eigen::Isometry3d de =
          estimate[s][i].T_world_body.inverse() * estimate[s][j].T_world_body;
      const Eigen::Isometry3d dt = truth[s][i].T_world_body.inverse() * truth[s][j].T_world_body;
      rpe_sum += (dt.inverse() * de).translation().norm() / (path[j] - path[i]) * 100.0;
      ++rpe_n;
    }
  }
  out.poses = src.size();
  if (src.empty()) return out;
  out.ate_m = std::sqrt(sum / double(src.size()));
  const auto fit = rigidAlign(src, dst, AlignMode::Full);
  out.ate_aligned_m = fit.ok ? fit.rmse_m : out.ate_m;
  out.rpe_percent = rpe_n ? rpe_sum / double(rpe_n) : 0.0;
  return out;
}

Eigen::Isometry3d enuToEnu(const io::EnuFrame& from, const io::EnuFrame& to) {
  std::vector<Eigen::Vector3d> src, dst;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1000, 0, 0), Eigen::Vector3d(0, 1000, 0),
        Eigen::Vector3d(0, 0, 100), Eigen::Vector3d(-700, 500, 30)})
    src.push_back(p), dst.push_back(to.toEnu(from.toGeodetic(p)));
  return rigidAlign(src, dst, AlignMode::Full).T_dst_src;
}

}  // namespace umf::eval
