#include "pipeline/input_check.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/input_file.h"
#include "export/las.h"
#include "io/checkpoints.h"
#include "io/pcd.h"
#include "io/rosbag.h"
#include "io/rtk.h"
#include "io/session.h"
#include "io/tum.h"
#include "project/project.h"

namespace fs = std::filesystem;

namespace umf::pipeline {
namespace {

// ", bounds …, by point source (session) id: 1: n, 2: n": what a map holds, to compare two.
std::string lasContents(const exporter::LasData& d) {
  std::map<int, size_t> by_source;
  for (const auto& p : d.points) ++by_source[p.source_id];
  char bounds[160];
  std::snprintf(bounds, sizeof bounds, ", bounds %.3f %.3f %.3f .. %.3f %.3f %.3f",
                d.header.min.x(), d.header.min.y(), d.header.min.z(), d.header.max.x(),
                d.header.max.y(), d.header.max.z());
  std::string text = bounds;
  if (by_source.empty()) return text;
  text += ", by point source id:";
  for (const auto& [id, n] : by_source) {
    char entry[48];
    std::snprintf(entry, sizeof entry, " %d: %zu,", id, n);
    text += entry;
  }
  text.pop_back();
  return text;
}

std::string lowercaseExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// A .csv is a checkpoint file when its opening lines name a CRS or its header starts with
// "id,"; anything else (and anything that is not a regular file) is read as RTK.
bool looksLikeCheckpoints(const std::string& path) {
  if (!checkInputFile(path)) return false;
  std::ifstream in(path, std::ios::binary);
  LineReader reader(in);
  std::string line;
  for (int n = 0; n < 8 && reader.next(line); ++n) {
    if (line.rfind('#', 0) == 0 && line.find("crs:") != std::string::npos) return true;
    if (!line.empty() && line[0] != '#') return line.rfind("id,", 0) == 0;
  }
  return false;
}

void takeRtk(InputCheck& check, const io::RtkReadResult& r) {
  check.summary = std::to_string(r.samples.size()) + " fixes kept";
  check.warnings.insert(check.warnings.end(), r.warnings.begin(), r.warnings.end());
  if (!r.time_base_assumed.empty()) check.warnings.push_back(r.time_base_assumed);
  if (r.samples.empty()) check.warnings.push_back(check.path + ": no usable fix");
}

void checkSession(InputCheck& check) {
  auto s = io::loadSession(check.path);
  if (!s) {
    check.error = s.error();
    return;
  }
  check.warnings = s->warnings;
  size_t points = 0;
  for (size_t i = 0; i < s->scan_paths.size(); ++i) {
    if (s->scan_paths[i].empty()) continue;
    auto cloud = io::loadScan(*s, i);
    if (!cloud) {
      check.error = cloud.error();
      return;
    }
    points += cloud->size();
  }
  check.summary = std::to_string(s->poses.size()) + " poses, " + std::to_string(s->scanCount()) +
                  " scans (" + std::to_string(points) + " points), " +
                  std::to_string(s->rtk.size()) + " RTK fixes";
  check.ok = true;
}

void checkFile(InputCheck& check) {
  const std::string& path = check.path;
  auto take = [&](auto&& result, auto&& describe) {
    if (!result) {
      check.error = result.error();
      return;
    }
    describe(*result);
    check.ok = true;
  };
  if (check.kind == "pcd")
    take(io::readPcd(path),
         [&](const PointCloud& c) { check.summary = std::to_string(c.size()) + " points"; });
  else if (check.kind == "tum")
    take(io::readTum(path),
         [&](const Trajectory& t) { check.summary = std::to_string(t.size()) + " poses"; });
  else if (check.kind == "rtk-csv")
    take(io::readRtkCsv(path), [&](const io::RtkReadResult& r) { takeRtk(check, r); });
  else if (check.kind == "checkpoints")
    take(io::readCheckpointsCsv(path), [&](const std::vector<io::Checkpoint>& points) {
      size_t corners = 0;
      for (const auto& c : points) corners += c.kind == io::CheckpointKind::Corner ? 1 : 0;
      check.summary = std::to_string(points.size()) + " checkpoints (" +
                      std::to_string(points.size() - corners) + " ground, " +
                      std::to_string(corners) + " corner)";
    });
  else if (check.kind == "nmea")
    take(io::readNmea(path), [&](const io::RtkReadResult& r) { takeRtk(check, r); });
  else if (check.kind == "rosbag")
    take(io::readRosbagRtk(path), [&](const io::RosbagRtk& r) { takeRtk(check, r.rtk); });
  else if (check.kind == "las")
    take(exporter::readLas(path), [&](const exporter::LasData& d) {
      check.summary = std::to_string(d.points.size()) + " points, LAS " +
                      std::to_string(d.header.version_major) + "." +
                      std::to_string(d.header.version_minor) + lasContents(d);
    });
  else if (check.kind == "project")
    take(project::loadProject(path), [&](const project::Project& p) {
      check.summary = std::to_string(p.sessions.size()) + " sessions, " +
                      std::to_string(p.loop_decisions.size()) + " loop decisions";
    });
}

}  // namespace

std::string inputKindOf(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return "session";
  if (fs::path(path).filename() == "session.json") return "session-json";
  const std::string ext = lowercaseExtension(path);
  if (ext == ".pcd") return "pcd";
  if (ext == ".txt" || ext == ".tum") return "tum";
  if (ext == ".csv") return looksLikeCheckpoints(path) ? "checkpoints" : "rtk-csv";
  if (ext == ".nmea" || ext == ".gps" || ext == ".log") return "nmea";
  if (ext == ".bag") return "rosbag";
  if (ext == ".las") return "las";
  if (ext == ".json") return "project";
  return {};
}

InputCheck checkInput(const std::string& path) {
  InputCheck check;
  check.path = path;
  check.kind = inputKindOf(path);
  try {
    if (check.kind == "session-json") {  // a session.json is checked with its folder
      check.kind = "session";
      check.path = fs::path(path).parent_path().string();
    }
    if (check.kind.empty())
      check.error = Error{ErrorCode::InvalidArgument,
                          "cannot tell what this is (a session folder, .pcd, .txt poses, .csv, "
                          ".nmea, .bag, .las or project .json)",
                          path, -1, -1};
    else if (check.kind == "session")
      checkSession(check);
    else
      checkFile(check);
  } catch (const std::exception& e) {  // the barrier: a reader that throws is a bug, not a crash
    check.ok = false;
    check.error =
        Error{ErrorCode::InvalidArgument, std::string("internal error: ") + e.what(), path, -1, -1};
  }
  return check;
}

}  // namespace umf::pipeline
