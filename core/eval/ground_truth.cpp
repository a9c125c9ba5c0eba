#include "eval/ground_truth.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/trajectory_eval.h"
#include "io/pcd.h"
#include "io/tum.h"

namespace umf::eval {

Expected<GroundTruth> readGroundTruth(const std::string& folder) {
  const std::string truth_path = folder + "/ground_truth/truth.json";
  std::ifstream in(truth_path);
  if (!in) return fail(ErrorCode::FileNotFound, "no ground truth", truth_path);
  GroundTruth t;
  try {
    const auto j = nlohmann::json::parse(in);
    t.rtk_time_offset_s = j.at("rtk_time_offset_s").get<double>();
    const auto& o = j.at("enu_origin");
    t.enu_origin = {o.at(0).get<double>(), o.at(1).get<double>(), o.at(2).get<double>()};
  } catch (const std::exception& e) {
    return fail(ErrorCode::BadValue, std::string("bad truth.json: ") + e.what(), truth_path);
  }
  auto poses = io::readTum(folder + "/ground_truth/poses.txt");
  if (!poses) return tl::unexpected(poses.error());
  t.poses = std::move(*poses);
  const std::string map = folder + "/ground_truth/map.pcd";
  if (std::filesystem::exists(map)) t.map_path = map;
  return t;
}

Expected<SurveyTruth> readSurveyTruth(const std::vector<io::Session>& sessions,
                                      const io::EnuFrame& project, bool need_map) {
  SurveyTruth t;
  for (const auto& s : sessions) {
    auto gt = readGroundTruth(s.folder);
    if (!gt) return tl::unexpected(gt.error());
    const Eigen::Isometry3d T = enuToEnu(io::EnuFrame(gt->enu_origin), project);
    for (auto& p : gt->poses) p.T_world_body = T * p.T_world_body;
    t.poses.push_back(std::move(gt->poses));
    if (t.reference.empty() && !gt->map_path.empty()) {
      auto map = io::readPcd(gt->map_path);
      if (!map) return tl::unexpected(map.error());
      const Eigen::Isometry3f Tf = T.cast<float>();
      for (const auto& p : map->points) t.reference.push_back(Tf * p);
    }
  }
  if (t.reference.empty() && need_map)
    return fail(ErrorCode::FileNotFound, "no session has a reference map",
                sessions.empty() ? "" : sessions.front().folder + "/ground_truth/map.pcd");
  return t;
}

}  // namespace umf::eval
