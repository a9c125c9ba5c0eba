#pragma once
// The workflow's missing steps as Slurm batch scripts: one job array per kind of step
// (prepare per session, export per map part) or one job (solve, merge), chained with
// --dependency=afterok so each starts when the one before has finished without error, and a
// submit.sh that submits them in order and records the job ids. The scheduler does the
// scheduling; the cache decides what is left to do.
#include <string>
#include <vector>

#include "common/error.h"
#include "pipeline/workflow.h"

namespace umf::pipeline {

struct SlurmSettings {
  std::string cli;        ///< the uav-mapfusion-cli the jobs run (absolute path)
  std::string partition;  ///< empty: the cluster's default
  std::string account;    ///< empty: the user's default
  int solve_cpus = 2;     ///< the solve step's --cpus-per-task (its stages use every core)
  /// Passed to every step, shell-quoted: --out DIR, --cache DIR, --tiles N, --crs, --stride.
  std::string step_arguments;
};

/// Memory a step asks for, MB: estimated from the scan data the project reads (the solve step
/// holds every keyframe's submap and the fine stage's plane map; the others stream).
int stepMemoryMb(StepKind kind, const ProjectRun& run);

struct SlurmJob {
  StepKind kind = StepKind::Prepare;
  /// The array's task ids, missing steps only: session ids (prepare), parts 1 … N (export).
  std::vector<int> indices;
  std::string script;  ///< the sbatch file's text
  std::string file;    ///< its name in the workflow folder
};

/// The jobs for the steps of `steps` not yet done, in dependency order; empty when the merge
/// is done (the delivered map is there).
std::vector<SlurmJob> slurmJobs(const ProjectRun& run, const std::vector<WorkflowStep>& steps,
                                const SlurmSettings& settings, const std::string& workflow_dir);

/// Writes the jobs' scripts and submit.sh into `workflow_dir`; returns submit.sh's path.
Expected<std::string> writeSlurmWorkflow(const std::vector<SlurmJob>& jobs,
                                         const std::string& workflow_dir);

/// A word for a shell command line, single-quoted.
std::string shellQuoted(const std::string& word);

}  // namespace umf::pipeline
