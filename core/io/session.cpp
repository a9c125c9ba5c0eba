#include "io/session.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/input_file.h"
#include "common/json_input.h"

#include "io/pcd.h"
#include "io/rosbag.h"
#include "io/tum.h"

namespace fs = std::filesystem;

namespace umf::io {
namespace {

// Filesystem queries that never throw (an unreadable folder or an over-long path is "absent").
bool pathExists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}
bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
fs::path absoluteOf(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

Expected<SessionInfo> readSessionInfo(const fs::path& path, const std::string& default_name) {
  SessionInfo info;
  info.name = default_name;
  std::error_code ec;
  if (!fs::exists(path, ec)) return info;
  auto j = readJsonObjectFile(path.string());
  if (!j) return tl::unexpected(j.error());
  JsonFields fields(*j, "", path.string());
  fields.text("name", info.name);
  fields.integer("id", 1, 65535, info.id);
  fields.text("lidar", info.lidar);
  std::string frame = "body";
  fields.text("scan_frame", frame);
  if (frame != "body" && frame != "odom")
    fields.failAt("scan_frame", "must be \"body\" or \"odom\", not \"" + frame + "\"");
  info.scan_frame = frame == "odom" ? ScanFrame::Odometry : ScanFrame::Body;
  std::vector<double> origin;
  fields.numbers("enu_origin", 3, origin);
  if (origin.size() == 3) {
    if (std::abs(origin[0]) > 90 || std::abs(origin[1]) > 180 || std::abs(origin[2]) > 10000)
      fields.failAt("enu_origin", "[lat, lon, h] outside the Earth");
    info.enu_origin = Geodetic{origin[0], origin[1], origin[2]};
  }
  fields.boolean("allow_missing_scans", info.allow_missing_scans);
  if (fields.has("rtk_time_base")) {
    std::string name;
    fields.text("rtk_time_base", name);
    TimeBase base;
    base.declared = true;
    if (auto kind = timeBaseFromName(name))
      base.kind = *kind;
    else if (fields.ok())
      fields.failAt("rtk_time_base", kind.error().message);
    fields.integer("gps_week", 0, 10000, base.gps_week);
    std::string date;
    fields.text("rtk_date", date);
    if (!date.empty() &&
        (std::sscanf(date.c_str(), "%4d-%2d-%2d", &base.year, &base.month, &base.day) != 3 ||
         base.year < 1980 || base.month < 1 || base.month > 12 || base.day < 1 || base.day > 31))
      fields.failAt("rtk_date", "expected a date YYYY-MM-DD, found \"" + date + "\"");
    info.rtk_time_base = base;
  }
  if (!fields.ok()) return tl::unexpected(fields.error());
  if (info.name.empty()) info.name = default_name;
  return info;
}

// Maps each PCD in `dir` to its pose: by a 6-decimal timestamp name or a 0-based index name.
Expected<std::vector<std::string>> matchScans(const fs::path& dir, const Trajectory& poses,
                                              bool allow_missing,
                                              std::vector<std::string>& warnings) {
  std::vector<std::string> paths(poses.size());
  if (!isDirectory(dir)) return fail(ErrorCode::FileNotFound, "no scans folder", dir.string());
  std::map<int64_t, size_t> by_microsecond;
  for (size_t i = 0; i < poses.size(); ++i) by_microsecond[std::llround(poses[i].t_s * 1e6)] = i;
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".pcd") files.push_back(it->path());
  if (ec)
    return fail(ErrorCode::CannotOpen, "cannot list the scans: " + ec.message(), dir.string());
  std::sort(files.begin(), files.end());
  int orphans = 0;
  for (const auto& file : files) {
    const std::string stem = file.stem().string();
    const bool is_index = !stem.empty() && std::all_of(stem.begin(), stem.end(), ::isdigit);
    std::optional<size_t> index;
    if (is_index) {
      int64_t k = 0;
      if (!parseInteger(stem, 0, INT64_MAX, k))
        return fail(ErrorCode::ScanPoseMismatch, "scan index overflows", file.string());
      if (uint64_t(k) < poses.size()) index = size_t(k);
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
    if (!paths[*index].empty())
      return fail(ErrorCode::ScanPoseMismatch,
                  "maps to the same pose (line " + std::to_string(*index + 1) +
                      " of the poses) as " + fs::path(paths[*index]).filename().string(),
                  file.string());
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

// Receivers log at 0.05 to 20 Hz. Epochs a median of minutes apart (or under a millisecond)
// mean a time column in another unit, milliseconds or hours, not RTK that DTW could align.
std::string implausibleRtkRate(const std::vector<RtkSample>& rtk) {
  if (rtk.size() < 3) return {};
  std::vector<double> steps;
  for (size_t i = 1; i < rtk.size(); ++i) steps.push_back(rtk[i].t_s - rtk[i - 1].t_s);
  std::nth_element(steps.begin(), steps.begin() + long(steps.size() / 2), steps.end());
  const double median = steps[steps.size() / 2];
  if (median <= 30.0 && median >= 1e-3) return {};
  char text[160];
  std::snprintf(text, sizeof text,
                "RTK epochs are a median %.6g s apart, not a receiver's 0.05-20 Hz: is the time "
                "column in %s?",
                median, median > 30.0 ? "milliseconds or microseconds" : "hours or days");
  return text;
}

Expected<void> loadRtk(Session& s, const fs::path& folder, const ImportOptions& options) {
  Expected<RtkReadResult> read = RtkReadResult{};
  if (pathExists(folder / "rtk.csv")) {
    s.rtk_path = (folder / "rtk.csv").string();
    read = readRtkCsv(s.rtk_path, s.info.enu_origin, options.sigma_table);
  } else if (pathExists(folder / "rtk.nmea")) {
    s.rtk_path = (folder / "rtk.nmea").string();
    read = readNmea(s.rtk_path, options.sigma_table);
  } else if (pathExists(folder / "rtk.bag")) {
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
  // A declaration wins (a date declared for a dateless NMEA log completes it); what the reader
  // had to assume is shown only without one.
  s.rtk_time_base = s.info.rtk_time_base ? *s.info.rtk_time_base : read->time_base;
  if (!s.info.rtk_time_base && !read->time_base_assumed.empty())
    s.warnings.push_back(read->time_base_assumed);
  s.rtk = std::move(read->samples);
  const std::string implausible = implausibleRtkRate(s.rtk);
  s.rtk_bad_checksums = read->bad_checksums;
  s.warnings.insert(s.warnings.end(), read->warnings.begin(), read->warnings.end());
  if (!implausible.empty()) {
    s.warnings.push_back(s.rtk_path + ": " + implausible + ": the session runs LiDAR-only");
    s.rtk.clear();
  } else if (s.rtk.empty()) {
    s.warnings.push_back(s.rtk_path + ": no RTK fix at all: the session runs LiDAR-only");
  }
  return {};
}

}  // namespace

std::string safeFileName(const std::string& name) {
  std::string out;
  for (size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    // The length of a well-formed UTF-8 sequence starting here (0: not one).
    size_t length = c < 0x80           ? 1
                    : (c >> 5) == 0x6  ? 2
                    : (c >> 4) == 0xe  ? 3
                    : (c >> 3) == 0x1e ? 4
                                       : 0;
    for (size_t k = 1; k < length; ++k)
      if (i + k >= name.size() || (static_cast<unsigned char>(name[i + k]) >> 6) != 0x2) length = 0;
    if (length == 0) {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      out += escaped;
    } else if (length > 1) {
      out.append(name, i, length);
      i += length - 1;
    } else if (c < 0x20 || c == 0x7f || c == '/' || c == '\\' || (c == '.' && out.empty())) {
      out += '_';
    } else {
      out += char(c);
    }
  }
  return out.empty() ? "session" : out;
}

Expected<void> checkSessionSet(std::vector<Session>& sessions, std::vector<std::string>& warnings) {
  std::map<std::string, size_t> folders;
  std::map<int, size_t> ids;
  for (size_t i = 0; i < sessions.size(); ++i) {
    const Session& s = sessions[i];
    if (auto [it, fresh] = folders.emplace(s.folder, i); !fresh)
      return fail(ErrorCode::InvalidArgument, "this session folder is listed twice", s.folder);
    if (s.info.id != 0)
      if (auto [it, fresh] = ids.emplace(s.info.id, i); !fresh)
        return fail(ErrorCode::InvalidArgument,
                    "session id " + std::to_string(s.info.id) + " is also used by " +
                        sessions[it->second].folder,
                    s.folder);
  }
  std::map<std::string, int> uses;
  for (const auto& s : sessions) ++uses[safeFileName(s.info.name)];
  for (auto& s : sessions) {
    if (uses[safeFileName(s.info.name)] < 2) continue;
    const std::string renamed = s.info.name + "-" + std::to_string(s.info.id);
    warnings.push_back(s.folder + ": another session is also named \"" + s.info.name +
                       "\"; its outputs are named \"" + renamed + "\"");
    s.info.name = renamed;
  }
  return {};
}

size_t Session::scanCount() const {
  return size_t(std::count_if(scan_paths.begin(), scan_paths.end(),
                              [](const auto& p) { return !p.empty(); }));
}

Expected<Session> loadSession(const std::string& folder_text, const ImportOptions& options) {
  const fs::path folder(folder_text);
  if (!isDirectory(folder))
    return fail(ErrorCode::FileNotFound, "no such session folder", folder_text);
  Session s;
  s.folder = absoluteOf(folder).string();
  const std::string default_name = absoluteOf(folder).filename().string();
  fs::path poses_path, scans_dir;
  if (pathExists(folder / "poses.txt")) {
    s.layout = SessionLayout::SessionFolder;
    poses_path = folder / "poses.txt", scans_dir = folder / "scans";
  } else if (pathExists(folder / "Log" / "pcd" / "lidar_poses.txt")) {
    s.layout = SessionLayout::FastLivo2Log;
    poses_path = folder / "Log" / "pcd" / "lidar_poses.txt", scans_dir = folder / "Log" / "pcd";
  } else {
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
      const auto& entry = *it;
      const std::string stem = entry.path().stem().string();
      const bool numbered = !stem.empty() && std::all_of(stem.begin(), stem.end(), ::isdigit);
      if (entry.path().extension() != ".txt" || !numbered) continue;
      s.layout = SessionLayout::Lamm;
      poses_path = entry.path();
      scans_dir = isDirectory(folder / stem) ? folder / stem : folder;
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
  if (info.rtk_time_base) {
    const TimeBase& base = *info.rtk_time_base;
    j["rtk_time_base"] = timeBaseName(base.kind);
    if (base.gps_week >= 0) j["gps_week"] = base.gps_week;
    if (base.hasDate()) {
      char date[40];
      std::snprintf(date, sizeof date, "%04d-%02d-%02d", base.year, base.month, base.day);
      j["rtk_date"] = date;
    }
  }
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
