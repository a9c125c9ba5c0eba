#pragma once
// The pipeline as resumable steps on a content-addressed cache, for a cluster (or this
// machine) to run one by one: `prepare` per session (its keyframes, submaps and descriptors,
// and its own-frame RTK alignment), `verify-loops` per slice of the place-recognition queries
// (retrieval against every session's keyframes, descriptor check, ICP), `solve` (the rest of
// the scene graph, RTK stage, coarse, fine, the run's poses and report), `export` per map part
// (a share of a fixed ground grid) and `merge` (one LAS per scene, with the poses and the
// report, in the output folder). Each step's output is keyed by a hash of its inputs and
// parameters, written atomically, and found again instead of recomputed: re-running the
// workflow after a failure redoes only what is missing. The result is the same as `run`'s.
#include <string>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "export/map_export.h"
#include "pipeline/project_run.h"

namespace umf::pipeline {

enum class StepKind { Prepare, VerifyLoops, Solve, Export, Merge };
const char* stepName(StepKind kind);

struct WorkflowSettings {
  int loop_parts = 2;          ///< slices of the place-recognition queries
  int export_parts = 2;        ///< map parts exported independently
  double tile_cell_m = 100.0;  ///< the ground grid's cell (exporter::GroundTiles)
  /// > 0: the merge delivers each scene's map as a tile set of this size (map coordinates,
  /// exporter::writeLasTileSet) instead of one LAS
  double tile_set_m = 0.0;
  exporter::MapExportOptions map;  ///< CRS, scan stride (LAS only; PLY is not merged)
};

struct WorkflowStep {
  StepKind kind = StepKind::Prepare;
  int index = 0;       ///< session index (prepare), query slice (verify-loops), map part (export)
  std::string key;     ///< hash of everything its output depends on
  std::string output;  ///< the file or folder that holds its result
  bool done = false;   ///< the output is there
};

/// Every step of the workflow for `run`, in dependency order, with its key and whether its
/// output already exists (the merge step's output is `out_dir`).
std::vector<WorkflowStep> workflowSteps(const ProjectRun& run, const WorkflowSettings& settings,
                                        const std::string& out_dir);

/// The outcome of running one step: `skipped` when its output was already there.
struct StepOutcome {
  bool skipped = false;
  std::string summary;  ///< one line for the log
};

/// Runs `step` (one of workflowSteps(run, settings, out_dir)): skipped when done, else its
/// inputs must be done (an error names the missing one).
Expected<StepOutcome> runWorkflowStep(const ProjectRun& run, const WorkflowSettings& settings,
                                      const std::string& out_dir, const WorkflowStep& step,
                                      ProgressSink& progress = nullProgress());

/// The steps of `kind` in `steps`.
std::vector<const WorkflowStep*> stepsOf(const std::vector<WorkflowStep>& steps, StepKind kind);

}  // namespace umf::pipeline
