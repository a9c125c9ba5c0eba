#include "project/project.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

namespace fs = std::filesystem;
using nlohmann::json;

namespace umf::project {
namespace {

const std::set<std::string> kTopLevelKeys = {"schema_version", "name",           "sessions",
                                             "parameters",     "loop_decisions", "export",
                                             "enu_origin",     "height",         "caches"};
const std::set<std::string> kSessionKeys = {"path", "id", "visible", "color", "fixed", "force_rtk"};

const char* verdictName(LoopVerdict v) {
  return v == LoopVerdict::Reject ? "reject" : v == LoopVerdict::Accept ? "accept" : "add";
}

Expected<LoopVerdict> verdictFrom(const std::string& name, const std::string& path) {
  if (name == "reject") return LoopVerdict::Reject;
  if (name == "accept") return LoopVerdict::Accept;
  if (name == "add") return LoopVerdict::AddManual;
  return fail(ErrorCode::BadValue, "unknown loop verdict '" + name + "'", path);
}

// Keys of `object` not in `known`, as a JSON object text ("" when none).
std::string unknownKeys(const json& object, const std::set<std::string>& known) {
  json extra = json::object();
  for (const auto& [key, value] : object.items())
    if (!known.count(key)) extra[key] = value;
  return extra.empty() ? std::string() : extra.dump();
}

void mergeUnknown(json& object, const std::string& unknown) {
  if (unknown.empty()) return;
  const json extra = json::parse(unknown);
  for (const auto& [key, value] : extra.items())
    if (!object.contains(key)) object[key] = value;
}

// Schema 1 stored sessions as plain path strings; schema 2 as objects with id and display state.
void migrate(json& j) {
  int version = j.value("schema_version", 1);
  if (version == 1) {
    json sessions = json::array();
    int id = 1;
    const json old = j.value("sessions", json::array());
    for (const auto& s : old)
      sessions.push_back(s.is_string() ? json{{"path", s}, {"id", id++}} : s);
    j["sessions"] = sessions;
    version = 2;
  }
  j["schema_version"] = version;
}

json toJson(const Project& p, const fs::path& base) {
  json j;
  j["schema_version"] = kSchemaVersion;
  j["name"] = p.name;
  j["sessions"] = json::array();
  for (const auto& s : p.sessions) {
    json e = {{"path", fs::path(s.path).lexically_proximate(base).generic_string()},
              {"id", s.id},
              {"visible", s.visible},
              {"color", s.color},
              {"fixed", s.fixed},
              {"force_rtk", s.force_rtk}};
    mergeUnknown(e, s.unknown_json);
    j["sessions"].push_back(e);
  }
  j["parameters"] = json::object();
  for (const auto& [stage, values] : p.parameters)
    for (const auto& [key, value] : values)
      std::visit([&](const auto& v) { j["parameters"][stage][key] = v; }, value);
  j["loop_decisions"] = json::array();
  for (const auto& d : p.loop_decisions) {
    json e = {{"session_a", d.session_a},          {"time_a", d.time_a},
              {"session_b", d.session_b},          {"time_b", d.time_b},
              {"verdict", verdictName(d.verdict)}, {"note", d.note}};
    if (d.verdict == LoopVerdict::AddManual) {
      std::vector<double> row_major(16);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) row_major[size_t(4 * r + c)] = d.T_a_b(r, c);
      e["T_a_b"] = row_major;
    }
    j["loop_decisions"].push_back(e);
  }
  const auto& x = p.export_settings;
  j["export"] = {{"las", x.las},
                 {"ply", x.ply},
                 {"crs", x.crs},
                 {"per_session", x.per_session},
                 {"trajectories", x.trajectories}};
  if (p.enu_origin)
    j["enu_origin"] = {p.enu_origin->lat_deg, p.enu_origin->lon_deg, p.enu_origin->alt_m};
  j["height"] = {{"reference", p.height_reference}, {"geoid_separation_m", p.geoid_separation_m}};
  j["caches"] = json::object();
  for (const auto& [stage, c] : p.caches)
    j["caches"][stage] = {{"input_hash", c.input_hash}, {"file", c.file}};
  mergeUnknown(j, p.unknown_json);
  return j;
}

Expected<Project> fromJson(json j, const fs::path& base, const std::string& path) {
  const int version = j.value("schema_version", 1);
  if (version > kSchemaVersion)
    return fail(ErrorCode::UnsupportedVersion,
                "project schema " + std::to_string(version) +
                    " is newer than this version supports (" + std::to_string(kSchemaVersion) +
                    "): update UAV-MapFusion",
                path);
  migrate(j);
  Project p;
  p.name = j.value("name", fs::path(path).stem().string());
  // json::value() returns a temporary: keep each sub-document alive while iterating it.
  const json sessions = j.value("sessions", json::array());
  const json parameters = j.value("parameters", json::object());
  const json decisions = j.value("loop_decisions", json::array());
  const json caches = j.value("caches", json::object());
  for (const auto& e : sessions) {
    SessionEntry s;
    const fs::path stored = e.at("path").get<std::string>();
    s.path = (stored.is_absolute() ? stored : (base / stored)).lexically_normal().string();
    s.id = e.value("id", 0);
    s.visible = e.value("visible", true);
    s.color = e.value("color", 0u);
    s.fixed = e.value("fixed", false);
    s.force_rtk = e.value("force_rtk", false);
    s.unknown_json = unknownKeys(e, kSessionKeys);
    p.sessions.push_back(s);
  }
  for (const auto& [stage, values] : parameters.items())
    for (const auto& [key, v] : values.items()) {
      if (v.is_boolean())
        p.parameters[stage][key] = v.get<bool>();
      else if (v.is_number())
        p.parameters[stage][key] = v.get<double>();
      else if (v.is_string())
        p.parameters[stage][key] = v.get<std::string>();
    }
  for (const auto& e : decisions) {
    LoopDecision d;
    d.session_a = e.at("session_a"), d.session_b = e.at("session_b");
    d.time_a = e.at("time_a"), d.time_b = e.at("time_b");
    auto verdict = verdictFrom(e.value("verdict", "reject"), path);
    if (!verdict) return tl::unexpected(verdict.error());
    d.verdict = *verdict;
    d.note = e.value("note", "");
    if (e.contains("T_a_b")) {
      const auto T = e.at("T_a_b").get<std::vector<double>>();
      if (T.size() != 16) return fail(ErrorCode::BadValue, "T_a_b needs 16 numbers", path);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) d.T_a_b(r, c) = T[size_t(4 * r + c)];
    }
    p.loop_decisions.push_back(d);
  }
  if (j.contains("export")) {
    const auto& x = j["export"];
    p.export_settings = {x.value("las", true), x.value("ply", true), x.value("crs", "utm"),
                         x.value("per_session", false), x.value("trajectories", true)};
  }
  if (j.contains("enu_origin")) {
    const auto o = j["enu_origin"].get<std::vector<double>>();
    if (o.size() != 3) return fail(ErrorCode::BadValue, "enu_origin needs [lat, lon, alt]", path);
    p.enu_origin = io::Geodetic{o[0], o[1], o[2]};
  }
  if (j.contains("height")) {
    p.height_reference = j["height"].value("reference", "ellipsoidal");
    p.geoid_separation_m = j["height"].value("geoid_separation_m", 0.0);
  }
  for (const auto& [stage, c] : caches.items())
    p.caches[stage] = {c.value("input_hash", ""), c.value("file", "")};
  p.unknown_json = unknownKeys(j, kTopLevelKeys);
  return p;
}

Expected<void> writeAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) return fail(ErrorCode::WriteFailed, "cannot create " + temporary, path);
  const bool written = ::write(fd, text.data(), text.size()) == ssize_t(text.size());
  const bool synced = written && ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) {
    std::remove(temporary.c_str());
    return fail(ErrorCode::WriteFailed, "cannot write the project (disk full?)", path);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    return fail(ErrorCode::WriteFailed, "cannot replace the project file", path);
  }
  // Make the rename itself durable.
  const int dir = ::open(
      fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().c_str(), O_RDONLY);
  if (dir >= 0) ::fsync(dir), ::close(dir);
  return {};
}

}  // namespace

bool LoopDecision::sameLoop(const LoopDecision& o) const {
  auto near = [](double a, double b) { return std::abs(a - b) < 1e-4; };
  return (session_a == o.session_a && session_b == o.session_b && near(time_a, o.time_a) &&
          near(time_b, o.time_b)) ||
         (session_a == o.session_b && session_b == o.session_a && near(time_a, o.time_b) &&
          near(time_b, o.time_a));
}

std::string Project::checkConsistency() const {
  std::set<int> ids;
  for (const auto& s : sessions) {
    if (s.id < 1 || s.id > 65535)
      return "session " + s.path + " has id " + std::to_string(s.id) + " outside 1..65535";
    if (!ids.insert(s.id).second) return "session id " + std::to_string(s.id) + " is used twice";
  }
  for (const auto& d : loop_decisions)
    if (!ids.count(d.session_a) || !ids.count(d.session_b))
      return "a loop decision refers to session " +
             std::to_string(ids.count(d.session_a) ? d.session_b : d.session_a) +
             ", which is not in the project";
  return {};
}

int Project::nextFreeSessionId() const {
  int id = 1;
  while (session(id)) ++id;
  return id;
}

const SessionEntry* Project::session(int id) const {
  for (const auto& s : sessions)
    if (s.id == id) return &s;
  return nullptr;
}

Expected<Project> loadProject(const std::string& path) {
  if (!fs::exists(path)) return fail(ErrorCode::FileNotFound, "no such project file", path);
  std::ifstream in(path);
  if (!in) return fail(ErrorCode::CannotOpen, "cannot open for reading", path);
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    return fail(ErrorCode::BadValue, std::string("invalid JSON: ") + e.what(), path);
  }
  try {
    auto p = fromJson(std::move(j), fs::absolute(path).parent_path(), path);
    if (p) {
      if (const auto why = p->checkConsistency(); !why.empty())
        return fail(ErrorCode::BadValue, why, path);
    }
    return p;
  } catch (const json::exception& e) {
    return fail(ErrorCode::BadValue, std::string("unexpected value: ") + e.what(), path);
  }
}

Expected<void> saveProject(const Project& project, const std::string& path) {
  if (const auto why = project.checkConsistency(); !why.empty())
    return fail(ErrorCode::InvalidArgument, why, path);
  return writeAtomically(path, toJson(project, fs::absolute(path).parent_path()).dump(2) + "\n");
}

std::string autosavePath(const std::string& project_path) {
  return project_path + ".autosave";
}

Expected<void> autosave(const Project& project, const std::string& project_path) {
  // Paths stay relative to the project's folder, so a recovered autosave opens as the project.
  return writeAtomically(autosavePath(project_path),
                         toJson(project, fs::absolute(project_path).parent_path()).dump(2) + "\n");
}

bool hasRecovery(const std::string& project_path) {
  const std::string a = autosavePath(project_path);
  if (!fs::exists(a)) return false;
  if (!fs::exists(project_path)) return true;
  return fs::last_write_time(a) > fs::last_write_time(project_path);
}

void discardRecovery(const std::string& project_path) {
  std::error_code ec;
  fs::remove(autosavePath(project_path), ec);
}

std::string hashText(const std::string& text) {
  uint64_t h = 14695981039346656037ull;  // FNV offset basis
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", (unsigned long long)h);
  return out;
}

}  // namespace umf::project
