#pragma once
// The export stage of a run: what `run` writes into its output folder.
#include <string>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "export/map_export.h"
#include "io/checkpoints.h"
#include "io/session.h"
#include "pipeline/run.h"

namespace umf::pipeline {

struct OutputOptions {
  bool write_map = true;
  /// Overlap QA of the final poses: pairs that disagree, or overlap without a loop, flagged.
  bool check_overlap = true;
  exporter::MapExportOptions map;
  /// Surveyed checkpoints the final map is tested against (report.json "checkpoints");
  /// `checkpoints_file` names them in the report.
  std::vector<io::Checkpoint> checkpoints;
  std::string checkpoints_file;
};

/// The sessions of one delivered map and whether it is georeferenced: one map per scene graph,
/// or one of all sessions when the run found no scenes.
struct MapGroup {
  std::vector<int> sessions;
  bool georeferenced = false;
};
std::vector<MapGroup> mapGroups(const RunResult& result, size_t session_count);

/// Writes poses/<session>.txt, the map(s), report.json and figures.json into `out_dir`, after
/// the delivered map's own checks (overlap QA, checkpoints), which add their flags to `result`.
Expected<void> writeRunOutputs(const std::vector<io::Session>& sessions, RunResult& result,
                               const RunOptions& options, const OutputOptions& output,
                               const std::string& out_dir, ProgressSink& progress = nullProgress());

}  // namespace umf::pipeline
