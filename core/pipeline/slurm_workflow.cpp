#include "pipeline/slurm_workflow.h"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"

namespace fs = std::filesystem;

namespace umf::pipeline {
namespace {

double scanMegabytes(const ProjectRun& run) {
  double bytes = 0.0;
  std::error_code ec;
  for (const auto& s : run.sessions)
    for (const auto& scan : s.scan_paths)
      if (!scan.empty()) bytes += double(fs::file_size(scan, ec) * !ec);
  return bytes / 1e6;
}

// "1,3,5" of the array's task ids (Slurm takes a list as well as a range).
std::string arraySpec(const std::vector<int>& indices) {
  std::string spec;
  for (int i : indices) {
    if (!spec.empty()) spec += ',';
    spec += std::to_string(i);
  }
  return spec;
}

// The CLI command of one task: the array's task id names the session (its id), the query
// slice or the map part (1 … N).
std::string stepCommand(StepKind kind, const ProjectRun& run, const SlurmSettings& settings,
                        int loop_parts, int parts) {
  const std::string project = shellQuoted(run.path);
  std::string command = "exec " + shellQuoted(settings.cli) + " ";
  switch (kind) {
    case StepKind::Prepare:
      command += "prepare " + project + " --session \"$SLURM_ARRAY_TASK_ID\"";
      break;
    case StepKind::VerifyLoops:
      command += "verify-loops " + project + " --part \"$SLURM_ARRAY_TASK_ID/" +
                 std::to_string(loop_parts) + "\"";
      break;
    case StepKind::Solve:
      command += "solve " + project;
      break;
    case StepKind::Export:
      command +=
          "export " + project + " --tile \"$SLURM_ARRAY_TASK_ID/" + std::to_string(parts) + "\"";
      break;
    case StepKind::Merge:
      command += "merge-tiles " + project;
      break;
  }
  return command + " " + settings.step_arguments;
}

bool isArray(StepKind kind) {
  return kind == StepKind::Prepare || kind == StepKind::VerifyLoops || kind == StepKind::Export;
}

// Retrieval and ICP run in parallel within a task, as the solve does.
int cpusOf(StepKind kind, const SlurmSettings& settings) {
  return kind == StepKind::Solve || kind == StepKind::VerifyLoops ? settings.solve_cpus : 1;
}

std::string script(const SlurmJob& job, const ProjectRun& run, const SlurmSettings& settings,
                   const std::string& workflow_dir, int loop_parts, int parts) {
  const bool array = isArray(job.kind);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# UAV-MapFusion workflow step: " << stepName(job.kind) << " of " << run.path << "\n"
    << "#SBATCH --job-name=umf-" << stepName(job.kind) << "\n"
    << "#SBATCH --cpus-per-task=" << cpusOf(job.kind, settings) << "\n"
    << "#SBATCH --mem=" << stepMemoryMb(job.kind, run) << "M\n"
    << "#SBATCH --output=" << workflow_dir << "/logs/" << stepName(job.kind)
    << (array ? "-%A_%a.log" : "-%j.log") << "\n";
  if (array) s << "#SBATCH --array=" << arraySpec(job.indices) << "\n";
  if (!settings.partition.empty()) s << "#SBATCH --partition=" << settings.partition << "\n";
  if (!settings.account.empty()) s << "#SBATCH --account=" << settings.account << "\n";
  s << "set -euo pipefail\n" << stepCommand(job.kind, run, settings, loop_parts, parts) << "\n";
  return s.str();
}

}  // namespace

std::string shellQuoted(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

int stepMemoryMb(StepKind kind, const ProjectRun& run) {
  const double data_mb = scanMegabytes(run);
  switch (kind) {
    case StepKind::Solve:
      return int(std::max(2048.0, 1024.0 + 1.5 * data_mb));
    case StepKind::Prepare:  // one session's scans streamed, its submaps held
      return int(1024.0 + 0.5 * data_mb / double(std::max<size_t>(1, run.sessions.size())));
    case StepKind::VerifyLoops:  // every session's voxelised submaps and descriptors
      return int(1024.0 + 0.25 * data_mb);
    case StepKind::Export:
      return 1024;
    case StepKind::Merge:
      return 512;
  }
  return 1024;
}

std::vector<SlurmJob> slurmJobs(const ProjectRun& run, const std::vector<WorkflowStep>& steps,
                                const SlurmSettings& settings, const std::string& workflow_dir) {
  const int loop_parts = int(stepsOf(steps, StepKind::VerifyLoops).size());
  const int parts = int(stepsOf(steps, StepKind::Export).size());
  std::vector<SlurmJob> jobs;
  // The merged map is there: the workflow is complete even if a part's output was cleaned up.
  if (stepsOf(steps, StepKind::Merge).front()->done) return jobs;
  for (StepKind kind : {StepKind::Prepare, StepKind::VerifyLoops, StepKind::Solve, StepKind::Export,
                        StepKind::Merge}) {
    SlurmJob job;
    job.kind = kind;
    for (const auto* step : stepsOf(steps, kind))
      if (!step->done)
        job.indices.push_back(kind == StepKind::Prepare ? run.sessions[size_t(step->index)].info.id
                              : isArray(kind)           ? step->index + 1
                                                        : 0);
    if (job.indices.empty()) continue;
    job.file = std::string(stepName(kind)) + ".sbatch";
    job.script = script(job, run, settings, workflow_dir, loop_parts, parts);
    jobs.push_back(std::move(job));
  }
  return jobs;
}

Expected<std::string> writeSlurmWorkflow(const std::vector<SlurmJob>& jobs,
                                         const std::string& workflow_dir) {
  std::error_code ec;
  fs::create_directories(workflow_dir + "/logs", ec);
  if (ec) return fail(ErrorCode::WriteFailed, "cannot create the workflow folder", workflow_dir);
  std::ostringstream submit;
  submit << "#!/bin/bash\n"
         << "# Submits the workflow's missing steps, each after the one before has succeeded\n"
         << "# (a failed or cancelled step cancels the ones after it); job ids to jobs.txt.\n"
         << "set -euo pipefail\n"
         << "cd " << shellQuoted(workflow_dir) << "\n"
         << ": > jobs.txt\n"
         << "after=\n";
  for (const auto& job : jobs) {
    if (auto ok = writeFileAtomically(workflow_dir + "/" + job.file, job.script); !ok)
      return tl::unexpected(ok.error());
    submit
        << "id=$(sbatch --parsable --kill-on-invalid-dep=yes ${after:+--dependency=afterok:$after} "
        << job.file << ")\n"
        << "echo \"" << stepName(job.kind) << " ${id%%;*}\" >> jobs.txt\n"
        << "after=${id%%;*}\n";
  }
  submit << "cat jobs.txt\n";
  const std::string path = workflow_dir + "/submit.sh";
  if (auto ok = writeFileAtomically(path, submit.str()); !ok) return tl::unexpected(ok.error());
  return path;
}

}  // namespace umf::pipeline
