#include "eval/baselines.h"

#include <cmath>
#include <set>

#include "rtk/time_alignment.h"

namespace umf::eval {

std::vector<Trajectory> rtkOnlyPoses(const std::vector<io::Session>& sessions,
                                     const io::EnuFrame& frame) {
  std::vector<Trajectory> out;
  for (const auto& s : sessions) {
    const auto a = rtk::alignSessionRtk({s.info.name, s.poses, s.rtk}, frame);
    Trajectory t = s.poses;
    if (a.ok)
      for (auto& p : t) p.T_world_body = a.T_root_enu.inverse() * p.T_world_body;
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<std::pair<int, int>> overlappingPairs(const std::vector<Trajectory>& truth,
                                                  double share) {
  std::vector<std::set<std::pair<int, int>>> cells(truth.size());
  for (size_t s = 0; s < truth.size(); ++s)
    for (const auto& p : truth[s]) {
      const auto t = p.T_world_body.translation();
      for (int dx = -2; dx <= 2; ++dx)
        for (int dy = -2; dy <= 2; ++dy)
          cells[s].insert({int(std::floor(t.x() / 20.0)) + dx, int(std::floor(t.y() / 20.0)) + dy});
    }
  std::vector<std::pair<int, int>> out;
  for (size_t a = 0; a < truth.size(); ++a)
    for (size_t b = a + 1; b < truth.size(); ++b) {
      size_t common = 0;
      for (const auto& c : cells[a]) common += cells[b].count(c);
      if (double(common) >= share * double(std::min(cells[a].size(), cells[b].size())))
        out.push_back({int(a), int(b)});
    }
  return out;
}

}  // namespace umf::eval
