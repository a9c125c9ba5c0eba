#include "eval/loop_eval.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <unordered_set>

#include "common/rigid_align.h"
#include "place/voxel_grid.h"

namespace umf::eval {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

Eigen::Isometry3d truePose(const graph::Keyframe& kf, const std::vector<Trajectory>& truth) {
  return truth[size_t(kf.session)][kf.scan].T_world_body;
}

// The rigid transform that takes the root session's estimate onto its truth.
Eigen::Isometry3d rootToTruth(const std::vector<Trajectory>& estimate,
                              const std::vector<Trajectory>& truth, size_t root) {
  std::vector<Eigen::Vector3d> src, dst;
  for (size_t i = 0; i < estimate[root].size(); ++i)
    src.push_back(estimate[root][i].T_world_body.translation()),
        dst.push_back(truth[root][i].T_world_body.translation());
  return rigidAlign(src, dst, AlignMode::Full).T_dst_src;
}

// Occupied voxels of a keyframe's submap placed with its true pose.
std::unordered_set<place::VoxelKey> trueVoxels(const graph::Keyframe& kf,
                                               const std::vector<Trajectory>& truth, float voxel) {
  const Eigen::Isometry3f T =
      (truePose(kf, truth) * kf.T_odom_body.inverse() * kf.T_odom_submap).cast<float>();
  std::unordered_set<place::VoxelKey> out;
  for (const auto& p : kf.cloud) out.insert(place::voxelKey(place::voxelIndex(T * p, voxel)));
  return out;
}

}  // namespace

LoopTruth evaluateLoops(const graph::KeyframeSet& set, const std::vector<graph::Loop>& loops,
                        const std::vector<Trajectory>& truth, const LoopTruthConfig& c) {
  LoopTruth out;
  const auto& kfs = set.keyframes;
  for (const auto& l : loops) {
    const Eigen::Isometry3d T_true =
        truePose(kfs[l.kf_a], truth).inverse() * truePose(kfs[l.kf_b], truth);
    const Eigen::Isometry3d E = T_true.inverse() * l.T_a_b;
    const double te = E.translation().norm(),
                 re = Eigen::AngleAxisd(E.linear()).angle() * kRadToDeg;
    out.translation_error_m.push_back(te), out.rotation_error_deg.push_back(re);
    const Eigen::AngleAxisd rotation(E.linear());
    Eigen::Matrix<double, 6, 1> twist;
    twist << E.translation(), rotation.angle() * rotation.axis();
    out.error_twist.push_back(twist);
    out.loop_true.push_back(te < c.max_translation_m && re < c.max_rotation_deg);
  }
  std::set<std::pair<size_t, size_t>> found;
  for (size_t i = 0; i < loops.size(); ++i)
    if (loops[i].accepted && out.loop_true[i])
      found.insert(
          {std::min(loops[i].kf_a, loops[i].kf_b), std::max(loops[i].kf_a, loops[i].kf_b)});

  std::vector<std::unordered_set<place::VoxelKey>> voxels(kfs.size());
  for (size_t i = 0; i < kfs.size(); ++i)
    voxels[i] = trueVoxels(kfs[i], truth, float(c.overlap_voxel_m));
  std::set<std::pair<int, int>> session_pairs;
  std::vector<std::pair<size_t, size_t>> positive_pairs;
  for (size_t i = 0; i < kfs.size(); ++i)
    for (size_t j = i + 1; j < kfs.size(); ++j) {
      if (kfs[i].session == kfs[j].session && std::abs(kfs[i].t_s - kfs[j].t_s) < c.skip_intra_s)
        continue;
      if ((truePose(kfs[i], truth).translation() - truePose(kfs[j], truth).translation())
              .head<2>()
              .norm() > 200.0)
        continue;
      const auto& small = voxels[i].size() < voxels[j].size() ? voxels[i] : voxels[j];
      const auto& large = voxels[i].size() < voxels[j].size() ? voxels[j] : voxels[i];
      if (small.empty()) continue;
      size_t shared = 0;
      for (auto k : small) shared += large.count(k);
      if (double(shared) / double(small.size()) < c.overlap_min) continue;
      const bool inter = kfs[i].session != kfs[j].session;
      ++out.positives;
      positive_pairs.push_back({i, j});
      out.inter_positives += inter;
      const bool hit = found.count({i, j}) > 0;
      out.positives_found += hit;
      out.inter_found += inter && hit;
      if (inter)
        session_pairs.insert(
            {std::min(kfs[i].session, kfs[j].session), std::max(kfs[i].session, kfs[j].session)});
    }
  std::set<size_t> with_positive, with_found;
  for (const auto& [i, j] : positive_pairs) {
    with_positive.insert(std::max(i, j));
    if (found.count({i, j})) with_found.insert(std::max(i, j));
  }
  out.queries_with_positive = with_positive.size(), out.queries_found = with_found.size();
  out.overlapping_session_pairs.assign(session_pairs.begin(), session_pairs.end());
  return out;
}

double interSessionAte(const std::vector<Trajectory>& estimate,
                       const std::vector<Trajectory>& truth, size_t root) {
  const Eigen::Isometry3d T = rootToTruth(estimate, truth, root);
  double sum = 0.0;
  size_t n = 0;
  for (size_t s = 0; s < estimate.size(); ++s) {
    if (s == root) continue;
    for (size_t i = 0; i < estimate[s].size(); ++i, ++n)
      sum +=
          (T * estimate[s][i].T_world_body.translation() - truth[s][i].T_world_body.translation())
              .squaredNorm();
  }
  return n ? std::sqrt(sum / double(n)) : 0.0;
}

double offsetWhereSessionsMeet(const std::vector<Trajectory>& estimate,
                               const std::vector<Trajectory>& truth, size_t root,
                               const graph::KeyframeSet& set, const std::vector<graph::Loop>& loops,
                               const LoopTruth& lt) {
  const Eigen::Matrix3d R = rootToTruth(estimate, truth, root).linear();
  std::vector<double> errors;
  for (size_t i = 0; i < loops.size(); ++i) {
    const auto& l = loops[i];
    if (l.kind != graph::LoopKind::Inter || !l.accepted || !lt.loop_true[i]) continue;
    const auto& a = set.keyframes[l.kf_a];
    const auto& b = set.keyframes[l.kf_b];
    auto relative = [&](const std::vector<Trajectory>& poses) {
      return poses[size_t(b.session)][b.scan].T_world_body.translation() -
             poses[size_t(a.session)][a.scan].T_world_body.translation();
    };
    errors.push_back((R * relative(estimate) - relative(truth)).norm());
  }
  if (errors.empty()) return 0.0;
  std::nth_element(errors.begin(), errors.begin() + long(errors.size() / 2), errors.end());
  return errors[errors.size() / 2];
}

}  // namespace umf::eval
