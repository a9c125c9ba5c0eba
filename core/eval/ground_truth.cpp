#include "eval/ground_truth.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

}  // namespace umf::eval
