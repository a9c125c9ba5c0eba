#include "project/project.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "common/atomic_file.h"
#include "common/json_input.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace umf::project {
namespace {

// The folder relative paths in the project are stored against (never throws).
fs::path folderOf(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return (ec ? fs::path(path) : absolute).parent_path();
}

const std::set<std::string> kTopLevelKeys = {
    "schema_version", "name",       "sessions", "parameters", "loop_decisions",
    "export",         "enu_origin", "height",   "caches",     "checkpoints"};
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
    for (const auto& [key, value] : values) {
      json& slot = j["parameters"][stage][key];  // (clang 14 cannot capture a binding)
      std::visit([&slot](const auto& v) { slot = v; }, value);
    }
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
                 {"trajectories", x.trajectories},
                 {"class_rmse_v_m", x.class_rmse_v_m},
                 {"class_rmse_h_m", x.class_rmse_h_m}};
  if (p.enu_origin)
    j["enu_origin"] = {p.enu_origin->lat_deg, p.enu_origin->lon_deg, p.enu_origin->alt_m};
  j["height"] = {{"reference", p.height_reference}, {"geoid_separation_m", p.geoid_separation_m}};
  if (!p.checkpoints_path.empty())
    j["checkpoints"] = fs::path(p.checkpoints_path).lexically_proximate(base).generic_string();
  j["caches"] = json::object();
  for (const auto& [stage, c] : p.caches)
    j["caches"][stage] = {{"input_hash", c.input_hash}, {"file", c.file}};
  mergeUnknown(j, p.unknown_json);
  return j;
}

Expected<SessionEntry> sessionFrom(const json& e, const std::string& key_path, const fs::path& base,
                                   const std::string& path) {
  SessionEntry s;
  JsonFields fields(e, key_path, path);
  fields.require("path");
  std::string stored;
  fields.text("path", stored);
  if (fields.ok() && stored.empty()) fields.failAt("path", "must not be empty");
  fields.integer("id", 0, 65535, s.id);
  fields.boolean("visible", s.visible);
  fields.unsignedInteger("color", 0xffffff, s.color);
  fields.boolean("fixed", s.fixed);
  fields.boolean("force_rtk", s.force_rtk);
  if (!fields.ok()) return tl::unexpected(fields.error());
  const fs::path stored_path(stored);
  s.path =
      (stored_path.is_absolute() ? stored_path : (base / stored_path)).lexically_normal().string();
  s.unknown_json = unknownKeys(e, kSessionKeys);
  return s;
}

Expected<LoopDecision> decisionFrom(const json& e, const std::string& key_path,
                                    const std::string& path) {
  LoopDecision d;
  JsonFields fields(e, key_path, path);
  for (const char* key : {"session_a", "session_b", "time_a", "time_b"}) fields.require(key);
  fields.integer("session_a", 1, 65535, d.session_a);
  fields.integer("session_b", 1, 65535, d.session_b);
  fields.number("time_a", -1e12, 1e12, d.time_a);
  fields.number("time_b", -1e12, 1e12, d.time_b);
  std::string verdict = "reject";
  fields.text("verdict", verdict);
  fields.text("note", d.note);
  std::vector<double> T;
  fields.numbers("T_a_b", 16, T);
  if (!fields.ok()) return tl::unexpected(fields.error());
  auto parsed = verdictFrom(verdict, path);
  if (!parsed) {
    fields.failAt("verdict", "unknown loop verdict '" + verdict + "' (reject, accept or add)");
    return tl::unexpected(fields.error());
  }
  d.verdict = *parsed;
  if (T.size() == 16)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) d.T_a_b(r, c) = T[size_t(4 * r + c)];
  return d;
}

// Stage parameters: booleans, finite numbers and strings, by stage and key.
Expected<void> parametersFrom(const json& parameters, Project& p, const std::string& path) {
  for (const auto& [stage, values] : parameters.items()) {
    JsonFields stage_fields(values, "parameters." + stage, path);
    if (!stage_fields.ok()) return tl::unexpected(stage_fields.error());
    for (const auto& [key, v] : values.items()) {
      if (v.is_boolean())
        p.parameters[stage][key] = v.get<bool>();
      else if (v.is_number() && std::isfinite(v.get<double>()))
        p.parameters[stage][key] = v.get<double>();
      else if (v.is_string())
        p.parameters[stage][key] = v.get<std::string>();
      else
        return fail(ErrorCode::BadValue,
                    "parameters." + stage + "." + key +
                        ": expected a number, true / false or a "
                        "string, found " +
                        v.dump(),
                    path);
    }
  }
  return {};
}

Expected<Project> fromJson(json j, const fs::path& base, const std::string& path) {
  JsonFields top(j, "", path);
  int version = 1;
  top.integer("schema_version", 1, 1000000, version);
  if (!top.ok()) return tl::unexpected(top.error());
  if (version > kSchemaVersion)
    return fail(ErrorCode::UnsupportedVersion,
                "project schema " + std::to_string(version) +
                    " is newer than this version supports (" + std::to_string(kSchemaVersion) +
                    "): update UAV-MapFusion",
                path);
  if (const json* old = top.array("sessions"); old && version == 1)
    for (const auto& s : *old)
      if (!s.is_string() && !s.is_object())
        top.failAt("sessions", "schema 1 lists session folders as strings");
  if (!top.ok()) return tl::unexpected(top.error());
  migrate(j);
  JsonFields fields(j, "", path);
  Project p;
  p.name = fs::path(path).stem().string();
  fields.text("name", p.name);
  const json* sessions = fields.array("sessions");
  const json* parameters = fields.object("parameters");
  const json* decisions = fields.array("loop_decisions");
  const json* caches = fields.object("caches");
  const json* exports = fields.object("export");
  const json* height = fields.object("height");
  std::vector<double> origin;
  fields.numbers("enu_origin", 3, origin);
  if (!fields.ok()) return tl::unexpected(fields.error());
  for (size_t i = 0; sessions && i < sessions->size(); ++i) {
    auto s = sessionFrom((*sessions)[i], jsonIndexPath("sessions", i), base, path);
    if (!s) return tl::unexpected(s.error());
    p.sessions.push_back(*s);
  }
  if (parameters)
    if (auto ok = parametersFrom(*parameters, p, path); !ok) return tl::unexpected(ok.error());
  for (size_t i = 0; decisions && i < decisions->size(); ++i) {
    auto d = decisionFrom((*decisions)[i], jsonIndexPath("loop_decisions", i), path);
    if (!d) return tl::unexpected(d.error());
    p.loop_decisions.push_back(*d);
  }
  if (exports) {
    JsonFields x(*exports, "export", path);
    x.boolean("las", p.export_settings.las);
    x.boolean("ply", p.export_settings.ply);
    x.text("crs", p.export_settings.crs);
    x.boolean("per_session", p.export_settings.per_session);
    x.boolean("trajectories", p.export_settings.trajectories);
    x.number("class_rmse_v_m", 0.0, 100.0, p.export_settings.class_rmse_v_m);
    x.number("class_rmse_h_m", 0.0, 100.0, p.export_settings.class_rmse_h_m);
    if (p.export_settings.crs != "utm" && p.export_settings.crs != "enu")
      x.failAt("crs", "must be \"utm\" or \"enu\", not \"" + p.export_settings.crs + "\"");
    if (!x.ok()) return tl::unexpected(x.error());
  }
  if (origin.size() == 3) {
    if (std::abs(origin[0]) > 90 || std::abs(origin[1]) > 180 || std::abs(origin[2]) > 10000)
      return fail(ErrorCode::BadValue, "enu_origin: [lat, lon, h] outside the Earth", path);
    p.enu_origin = io::Geodetic{origin[0], origin[1], origin[2]};
  }
  if (height) {
    JsonFields h(*height, "height", path);
    h.text("reference", p.height_reference);
    h.number("geoid_separation_m", -200, 200, p.geoid_separation_m);
    if (p.height_reference != "ellipsoidal" && p.height_reference != "msl")
      h.failAt("reference",
               "must be \"ellipsoidal\" or \"msl\", not \"" + p.height_reference + "\"");
    if (!h.ok()) return tl::unexpected(h.error());
  }
  if (caches)
    for (const auto& [stage, c] : caches->items()) {
      JsonFields cache(c, "caches." + stage, path);
      CacheEntry entry;
      cache.text("input_hash", entry.input_hash);
      cache.text("file", entry.file);
      if (!cache.ok()) return tl::unexpected(cache.error());
      p.caches[stage] = entry;
    }
  std::string checkpoints;
  fields.text("checkpoints", checkpoints);
  if (!fields.ok()) return tl::unexpected(fields.error());
  if (!checkpoints.empty()) p.checkpoints_path = (base / checkpoints).lexically_normal().string();
  p.unknown_json = unknownKeys(j, kTopLevelKeys);
  return p;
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
  std::set<std::string> folders;
  for (const auto& s : sessions) {
    if (!folders.insert(fs::path(s.path).lexically_normal().string()).second)
      return "session folder " + s.path + " is listed twice";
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
  std::error_code ec;
  if (!fs::exists(path, ec)) return fail(ErrorCode::FileNotFound, "no such project file", path);
  auto j = readJsonObjectFile(path);
  if (!j) return tl::unexpected(j.error());
  try {
    auto p = fromJson(std::move(*j), folderOf(path), path);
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
  return writeFileAtomically(path, toJson(project, folderOf(path)).dump(2) + "\n");
}

std::string autosavePath(const std::string& project_path) {
  return project_path + ".autosave";
}

Expected<void> autosave(const Project& project, const std::string& project_path) {
  if (const auto why = project.checkConsistency(); !why.empty())
    return fail(ErrorCode::InvalidArgument, why, autosavePath(project_path));
  // Paths stay relative to the project's folder, so a recovered autosave opens as the project.
  return writeFileAtomically(autosavePath(project_path),
                             toJson(project, folderOf(project_path)).dump(2) + "\n");
}

bool hasRecovery(const std::string& project_path) {
  const std::string a = autosavePath(project_path);
  std::error_code ec;
  if (!fs::is_regular_file(a, ec)) return false;
  if (!fs::exists(project_path, ec)) return true;
  // By content: an autosave identical to the saved project holds nothing to recover, whatever
  // the clocks say; one that differs is offered unless the project was saved after it.
  auto read = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  if (read(a) == read(project_path)) return false;
  const auto autosaved = fs::last_write_time(a, ec), saved = fs::last_write_time(project_path, ec);
  return ec || autosaved >= saved;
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
