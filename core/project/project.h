#pragma once
// The project file: which sessions, every stage's parameters, every user decision and the
// keys of cached results. JSON with a schema version and migrations; session paths are stored
// relative to the project file; keys this version does not know are kept, not dropped.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/error.h"
#include "io/geo.h"

namespace umf::project {

constexpr int kSchemaVersion = 2;

struct SessionEntry {
  std::string path;  ///< absolute in memory, relative to the project file on disk
  int id = 0;        ///< LAS point source id, unique in the project
  bool visible = true;
  uint32_t color = 0;  ///< 0x00RRGGBB; 0 = the palette colour for its id
  bool fixed = false;  ///< held constant by the optimiser
  /// Keep the session's RTK although its self-check rejected it (the user's decision).
  bool force_rtk = false;
  std::string unknown_json;  ///< keys of this entry a newer version wrote, kept verbatim
};

enum class LoopVerdict { Reject, Accept, AddManual };

/// A user decision about one loop, identified by its two keyframes (session id + time).
struct LoopDecision {
  int session_a = 0, session_b = 0;
  double time_a = 0.0, time_b = 0.0;
  LoopVerdict verdict = LoopVerdict::Reject;
  Eigen::Matrix4d T_a_b = Eigen::Matrix4d::Identity();  ///< initial guess for manual loops
  std::string note;
  bool sameLoop(const LoopDecision& other) const;
};

struct ExportSettings {
  bool las = true, ply = true;
  std::string crs = "utm";  ///< "utm" or "enu"
  bool per_session = false;
  bool trajectories = true;
  /// The accuracy class the report tests the checkpoint RMSE against (m); 0: none chosen.
  double class_rmse_v_m = 0.0, class_rmse_h_m = 0.0;
};

/// A stage result on disk, valid while the hash of its inputs is unchanged.
struct CacheEntry {
  std::string input_hash;
  std::string file;  ///< relative to the project file
};

using ParameterValue = std::variant<double, bool, std::string>;
/// stage name -> parameter name -> value; only values that differ from the defaults.
using Parameters = std::map<std::string, std::map<std::string, ParameterValue>>;

struct Project {
  std::string name = "untitled";
  std::vector<SessionEntry> sessions;
  Parameters parameters;
  std::vector<LoopDecision> loop_decisions;
  ExportSettings export_settings;
  std::optional<io::Geodetic> enu_origin;        ///< set by the user; else the default origin
  std::string height_reference = "ellipsoidal";  ///< or "msl" (with geoid separation)
  double geoid_separation_m = 0.0;
  std::map<std::string, CacheEntry> caches;  ///< stage name -> cache
  /// Surveyed checkpoints (io/checkpoints.h CSV): absolute in memory, relative on disk.
  std::string checkpoints_path;
  std::string unknown_json;  ///< top-level keys a newer minor version wrote, kept verbatim

  /// Empty when consistent; else what is wrong (duplicate ids, ids out of 1..65535,
  /// decisions about sessions not in the project).
  std::string checkConsistency() const;
  int nextFreeSessionId() const;
  const SessionEntry* session(int id) const;
};

Expected<Project> loadProject(const std::string& path);
/// Atomic: writes a temporary file beside `path`, fsyncs it and renames it over `path`.
Expected<void> saveProject(const Project& project, const std::string& path);

/// Autosave beside the project (`<path>.autosave`), and the crash-recovery check: an
/// autosave newer than the project means the last session ended without saving.
std::string autosavePath(const std::string& project_path);
Expected<void> autosave(const Project& project, const std::string& project_path);
bool hasRecovery(const std::string& project_path);
void discardRecovery(const std::string& project_path);

/// FNV-1a 64-bit hash, hex: the key of a result cache.
std::string hashText(const std::string& text);

}  // namespace umf::project
