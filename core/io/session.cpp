#include "io/session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "io/pcd.h"
#include "io/rosbag.h"
#include "io/tum.h"

namespace fs = std::filesystem;

namespace umf::io {
namespace {

Expected<SessionInfo> readSessionInfo(const fs::path& path, const std::string& default_name) {
  SessionInfo info;
  info.name = default_name;
  if (!fs::exists(path)) return info;
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    return fail(ErrorCode::BadValue, std::string("invalid JSON: ") + e.what(), path.string());
  }
  try {
    if (j.contains("name")) info.name = j.at("name").get<std::string>();
    if (j.contains("id")) info.id = j.at("id").get<int>();
    if (j.contains("lidar")) info.lidar = j.at("lidar").get<std::string>();
    if (j.contains("scan_frame")) {
      const auto frame = j.at("scan_frame").get<std::string>();
      if (frame != "body" && frame != "odom")
        return fail(ErrorCode::BadValue,
                    "scan_frame must be \"body\" or \"odom\", not \"" + frame + "\"",
                    path.string());
      info.scan_frame = frame == "odom" ? ScanFrame::Odometry : ScanFrame::Body;
    }
    if (j.contains("enu_origin")) {
      const auto o = j.at("enu_origin").get<std::vector<double>>();
      if (o.size() != 3)
        return fail(ErrorCode::BadValue, "enu_origin needs [lat, lon, alt]", path.string());
      info.enu_origin = Geodetic{o[0], o[1], o[2]};
    }
    if (j.contains("allow_missing_scans"))
      info.allow_missing_scans = j.at("allow_missing_scans").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    return fail(ErrorCode::BadValue, std::string("wrong value type: ") + e.what(), path.string());
  }
  if (info.id < 0 || info.id > 65535)
    return fail(ErrorCode::BadValue, "id " + std::to_string(info.id) + " is outside 1..65535",
                path.string());
  return info;
}

// Maps each PCD in `dir` to its pose: by a 6-decimal timestamp name or a 0-based index name.
Expected<std::vector<std::string>> matchScans(const fs::path& dir, const Trajectory& poses,
                                              bool allow_missing,
                                              std::vector<std::string>& warnings) {
  std::vector<std::string> paths(poses.size());
  if (!fs::is_directory(dir)) return fail(ErrorCode::FileNotFound, "no scans folder", dir.string());
  std::map<int64_t, size_t> by_microsecond;
  for (size_t i = 0; i < poses.size(); ++i) by_microsecond[std::llround(poses[i].t_s * 1e6)] = i;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".pcd") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  int orphans = 0;
  for (const auto& file : files) {
    const std::string stem = file.stem().string();
    const bool is_index = !stem.empty() && std::all_of(stem.begin(), stem.end(), ::isdigit);
    std::optional<size_t> index;
    if (is_index) {
      const size_t k = std::stoull(stem);
      if (k < poses.size()) index = k;
    } else {
      char* end = nullptr;
      const double t = std::strtod(stem.c_str(), &end);
      if (end != stem.c_str() && *end == '\0')
        if (auto it = by_microsecond.find(std::llround(t * 1e6)); it != by_microsecond.end())
          index = it->second;
    }
    if (!index) {
      if (!allow_missing)
        return fail(ErrorCode::ScanPoseMismatch, "scan has no pose in poses.txt", file.string());
      ++orphans;
      continue;
    }
    paths[*index] = file.string();
  }
  const auto missing = std::count(paths.begin(), paths.end(), std::string());
  if (missing && !allow_missing) {
    const size_t first =
        size_t(std::find(paths.begin(), paths.end(), std::string()) - paths.begin());
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "%lld poses have no scan (first: line %zu, t = %.6f)",
                  (long long)missing, first + 1, poses[first].t_s);
    return fail(ErrorCode::ScanPoseMismatch, buffer, dir.string());
  }
  if (missing)
    warnings.push_back(dir.string() + ": " + std::to_string(missing) + " poses without a scan");
  if (orphans)
    warnings.push_back(dir.string() + ": " + std::to_string(orphans) +
                       " scans without a pose ignored");
  return paths;
}

Expected<void> loadRtk(Session& s, const fs::path& folder, const ImportOptions& options) {
  Expected<RtkReadResult> read = RtkReadResult{};
  if (fs::exists(folder / "rtk.csv")) {
    s.rtk_path = (folder / "rtk.csv").string();
    read = readRtkCsv(s.rtk_path, s.info.enu_origin, options.sigma_table);
  } else if (fs::exists(folder / "rtk.nmea")) {
    s.rtk_path = (folder / "rtk.nmea").string();
    read = readNmea(s.rtk_path, options.sigma_table);
  } else if (fs::exists(folder / "rtk.bag")) {
    s.rtk_path = (folder / "rtk.bag").string();
    RosbagRtkOptions bag = options.rosbag;
    bag.sigma_table = options.sigma_table;
    auto r = readRosbagRtk(s.rtk_path, bag);
    if (!r) return tl::unexpected(r.error());
    read = std::move(r->rtk);
  } else {
    s.warnings.push_back(folder.string() +
                         ": no rtk.csv, rtk.nmea or rtk.bag: the session runs LiDAR-only");
    return {};
  }
  if (!read) return tl::unexpected(read.error());
  s.rtk = std::move(read->samples);
  s.rtk_bad_checksums = read->bad_checksums;
  s.warnings.insert(s.warnings.end(), read->warnings.begin(), read->warnings.end());
  if (s.rtk.empty())
    s.warnings.push_back(s.rtk_path + ": no RTK fix at all: the session runs LiDAR-only");
  return {};
}

}  // namespace

size_t Session::scanCount() const {
  return size_t(std::count_if(scan_paths.begin(), scan_paths.end(),
                              [](const auto& p) { return !p.empty(); }));
}

Expected<Session> loadSession(const std::string& folder_text, const ImportOptions& options) {
  const fs::path folder(folder_text);
  if (!fs::is_directory(folder))
    return fail(ErrorCode::FileNotFound, "no such session folder", folder_text);
  Session s;
  s.folder = fs::absolute(folder).lexically_normal().string();
  const std::string default_name = fs::absolute(folder).lexically_normal().filename().string();
  fs::path poses_path, scans_dir;
  if (fs::exists(folder / "poses.txt")) {
    s.layout = SessionLayout::SessionFolder;
    poses_path = folder / "poses.txt", scans_dir = folder / "scans";
  } else if (fs::exists(folder / "Log" / "pcd" / "lidar_poses.txt")) {
    s.layout = SessionLayout::FastLivo2Log;
    poses_path = folder / "Log" / "pcd" / "lidar_poses.txt", scans_dir = folder / "Log" / "pcd";
  } else {
    for (const auto& entry : fs::directory_iterator(folder)) {
      const std::string stem = entry.path().stem().string();
      const bool numbered = !stem.empty() && std::all_of(stem.begin(), stem.end(), ::isdigit);
      if (entry.path().extension() != ".txt" || !numbered) continue;
      s.layout = SessionLayout::Lamm;
      poses_path = entry.path();
      scans_dir = fs::is_directory(folder / stem) ? folder / stem : folder;
      break;
    }
    if (poses_path.empty())
      return fail(ErrorCode::FileNotFound,
                  "no poses.txt, Log/pcd/lidar_poses.txt or <seq>.txt: not a session folder",
                  folder_text);
  }
  auto info = readSessionInfo(folder / "session.json", default_name);
  if (!info) return tl::unexpected(info.error());
  s.info = *info;
  if (s.layout == SessionLayout::FastLivo2Log && options.fastlivo2_pcd_type == 0)
    s.info.scan_frame = ScanFrame::Odometry;
  auto poses = readTum(poses_path.string());
  if (!poses) return tl::unexpected(poses.error());
  if (poses->empty()) return fail(ErrorCode::BadValue, "no poses", poses_path.string());
  s.poses = std::move(*poses);
  auto scans = matchScans(scans_dir, s.poses, s.info.allow_missing_scans, s.warnings);
  if (!scans) return tl::unexpected(scans.error());
  s.scan_paths = std::move(*scans);
  if (auto rtk = loadRtk(s, folder, options); !rtk) return tl::unexpected(rtk.error());
  return s;
}

Expected<PointCloud> loadScan(const Session& session, size_t index) {
  if (index >= session.scan_paths.size() || session.scan_paths[index].empty())
    return fail(ErrorCode::ScanPoseMismatch, "pose " + std::to_string(index) + " has no scan",
                session.folder);
  auto cloud = readPcd(session.scan_paths[index]);
  if (!cloud) return cloud;
  if (session.info.scan_frame == ScanFrame::Odometry) {
    const Eigen::Isometry3f T_body_odom = session.poses[index].T_world_body.inverse().cast<float>();
    for (auto& p : cloud->points) p = T_body_odom * p;
  }
  return cloud;
}

Expected<void> writeSessionInfo(const std::string& path, const SessionInfo& info) {
  nlohmann::json j;
  j["name"] = info.name;
  if (info.id > 0) j["id"] = info.id;
  j["lidar"] = info.lidar;
  j["scan_frame"] = info.scan_frame == ScanFrame::Odometry ? "odom" : "body";
  if (info.enu_origin)
    j["enu_origin"] = {info.enu_origin->lat_deg, info.enu_origin->lon_deg, info.enu_origin->alt_m};
  j["allow_missing_scans"] = info.allow_missing_scans;
  std::ofstream out(path);
  if (!out) return fail(ErrorCode::WriteFailed, "cannot open for writing", path);
  out << j.dump(2) << "\n";
  if (!out) return fail(ErrorCode::WriteFailed, "write error", path);
  return {};
}

}  // namespace umf::io

namespace umf::io {

std::optional<Geodetic> defaultProjectOrigin(const std::vector<Session>& sessions) {
  const Session* root = nullptr;
  for (const auto& s : sessions)
    if (!root || s.info.id < root->info.id) root = &s;
  if (!root) return std::nullopt;
  for (const auto& r : root->rtk)
    if (r.fix == FixType::RtkFixed) return r.position;
  if (!root->rtk.empty()) return root->rtk.front().position;
  return root->info.enu_origin;
}

}  // namespace umf::io
