// The cluster workflow from the command line: its steps one by one (prepare, verify-loops
// --part, solve, export --tile, merge-tiles) and `batch`, which runs them here or hands them to
// Slurm. Argument parsing and printing only: the steps are core/pipeline/workflow, the scripts
// core/pipeline/slurm_workflow.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "common/memory.h"
#include "common/stage_timing.h"
#include "pipeline/slurm_workflow.h"
#include "pipeline/workflow.h"

namespace fs = std::filesystem;

namespace umf::cli {
namespace {

using pipeline::StepKind;

struct Workflow {
  pipeline::ProjectRun run;
  pipeline::WorkflowSettings settings;
  std::string out;  ///< absolute: where the merged map, poses and report go
  std::vector<pipeline::WorkflowStep> steps;
};

std::string absolute(const std::string& path) {
  std::error_code ec;
  const auto a = fs::absolute(path, ec);
  return ec ? path : a.lexically_normal().string();
}

// "i/N" with 1 <= i <= N.
bool parseTile(const std::string& text, int& part, int& parts) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    size_t used = 0;
    part = std::stoi(text.substr(0, slash), &used);
    if (used != slash) return false;
    parts = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return parts >= 1 && parts <= 4096 && part >= 1 && part <= parts;
}

tl::expected<Workflow, std::string> openWorkflow(const Options& o) {
  if (o.positional.size() != 1 || fs::path(o.positional[0]).extension() != ".json")
    return tl::unexpected(std::string("give one project file (.json)"));
  const auto out = o.value("out");
  if (!out) return tl::unexpected(std::string("--out DIR is required (the merged map's folder)"));
  Workflow w;
  w.out = absolute(*out);
  w.settings.export_parts = int(o.integerOr("tiles", 2));
  w.settings.loop_parts = int(o.integerOr("loop-parts", 2));
  if (w.settings.export_parts < 1 || w.settings.export_parts > 4096 || w.settings.loop_parts < 1 ||
      w.settings.loop_parts > 4096)
    return tl::unexpected(std::string("--tiles and --loop-parts: 1 to 4096"));
  if (auto tile = o.value("tile")) {
    int part = 0, parts = 0;
    if (!parseTile(*tile, part, parts))
      return tl::unexpected("--tile " + *tile + ": expected i/N with 1 <= i <= N");
    w.settings.export_parts = parts;
  }
  if (auto slice = o.value("part")) {
    int part = 0, parts = 0;
    if (!parseTile(*slice, part, parts))
      return tl::unexpected("--part " + *slice + ": expected i/N with 1 <= i <= N");
    w.settings.loop_parts = parts;
  }
  w.settings.tile_cell_m = o.numberOr("tile-size", 100.0);
  w.settings.tile_set_m = o.numberOr("tile-set", 0.0);
  const std::string crs = o.valueOr("crs", "utm");
  if (crs != "utm" && crs != "enu") return tl::unexpected("--crs " + crs + ": utm or enu");
  w.settings.map.crs = crs == "enu" ? exporter::CrsChoice::LocalEnu : exporter::CrsChoice::Utm;
  w.settings.map.scan_stride = int(o.integerOr("stride", 1));
  const std::string cache = o.value("cache") ? absolute(*o.value("cache")) : "";
  auto run = pipeline::loadProjectRun(absolute(o.positional[0]), cache);
  if (!run) return tl::unexpected(run.error().describe());
  for (const auto& warning : run->warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  w.run = std::move(*run);
  w.steps = pipeline::workflowSteps(w.run, w.settings, w.out);
  return w;
}

const pipeline::WorkflowStep* findStep(const Workflow& w, StepKind kind, int index) {
  for (const auto& s : w.steps)
    if (s.kind == kind && s.index == index) return &s;
  return nullptr;
}

int runStep(const Workflow& w, const pipeline::WorkflowStep& step, bool quiet) {
  auto progress = terminalProgress(quiet, std::string(pipeline::stepName(step.kind)) + " ");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = processCpuSeconds();
  const auto outcome = pipeline::runWorkflowStep(w.run, w.settings, w.out, step, progress);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!quiet) std::fprintf(stderr, "\n");
  if (!outcome) {
    std::fprintf(stderr, "%s: %s\n", pipeline::stepName(step.kind),
                 outcome.error().describe().c_str());
    return 1;
  }
  // Each step's own timing report (a cluster runs each in a process of its own).
  std::printf("%s %d: %s%s (%.1f s wall, %.1f s CPU, peak RSS %.0f MB)\n",
              pipeline::stepName(step.kind), step.index, outcome->skipped ? "skipped, " : "",
              outcome->summary.c_str(), wall_s, processCpuSeconds() - cpu0, peakRssMb());
  return 0;
}

// One step named on the command line: `prepare --session ID`, `verify-loops --part i/N`,
// `export --tile i/N`, or the single solve / merge step.
int stepCommand(const char* command, StepKind kind, const Options& o) {
  auto w = openWorkflow(o);
  if (!w) {
    std::fprintf(stderr, "%s: %s\n", command, w.error().c_str());
    return 2;
  }
  int index = 0;
  if (kind == StepKind::Prepare) {
    const auto id = o.integerOr("session", 0);
    index = -1;
    for (size_t s = 0; s < w->run.sessions.size(); ++s)
      if (w->run.sessions[s].info.id == id) index = int(s);
    if (index < 0) {
      std::fprintf(stderr, "%s: --session ID: no session with id %lld in the project\n", command,
                   static_cast<long long>(id));
      return 2;
    }
  }
  if (kind == StepKind::Export || kind == StepKind::VerifyLoops) {
    const char* option = kind == StepKind::Export ? "tile" : "part";
    int part = 0, parts = 0;
    if (!o.value(option) || !parseTile(*o.value(option), part, parts)) {
      std::fprintf(stderr, "%s: --%s i/N is required\n", command, option);
      return 2;
    }
    index = part - 1;
  }
  const auto* step = findStep(*w, kind, index);
  if (!step) return 2;
  return runStep(*w, *step, o.has("quiet"));
}

// The lines a shell command prints; none when it fails or is not installed (stderr dropped).
std::vector<std::string> commandLines(const std::string& command) {
  std::vector<std::string> lines;
  std::FILE* pipe = ::popen((command + " 2>/dev/null").c_str(), "r");
  if (!pipe) return lines;
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) lines.emplace_back(line);
  if (::pclose(pipe) != 0) lines.clear();  // sacct without accounting: an error, not data
  return lines;
}

int printStatus(const Workflow& w, const std::string& workflow_dir) {
  size_t done = 0;
  for (const auto& s : w.steps) {
    done += s.done;
    std::printf("%-12s %4d  %-7s %s  %s\n", pipeline::stepName(s.kind), s.index,
                s.done ? "done" : "missing", s.key.c_str(), s.output.c_str());
  }
  // The scheduler's view of the jobs the last submission recorded.
  std::ifstream jobs(workflow_dir + "/jobs.txt");
  std::string kind, id, ids;
  while (jobs >> kind >> id) ids += (ids.empty() ? "" : ",") + id;
  if (!ids.empty()) {
    std::printf("jobs of the last submission (%s):\n", ids.c_str());
    const auto queued = commandLines("squeue -h -j " + ids + " -o '%i %j %T %R'");
    for (const auto& line : queued) std::printf("  %s", line.c_str());
    if (queued.empty()) std::printf("  none queued or running\n");
    // The ended ones from the accounting (how each task ended), where the cluster keeps it.
    const auto ended =
        commandLines("sacct -n -X -P -j " + ids + " -o JobID,JobName,State,ExitCode,Elapsed");
    if (!ended.empty()) std::printf("accounting (job|name|state|exit|elapsed):\n");
    for (const auto& line : ended) std::printf("  %s", line.c_str());
  }
  const bool complete = w.steps.back().done;  // the merge: the delivered map is there
  const std::string where = complete ? ": complete, the map is in " + w.out : "";
  std::printf("%zu of %zu steps done%s\n", done, w.steps.size(), where.c_str());
  return complete ? 0 : 3;
}

std::string stepArguments(const Workflow& w, const Options& o) {
  std::ostringstream a;
  a.precision(17);
  a << "--out " << pipeline::shellQuoted(w.out) << " --cache "
    << pipeline::shellQuoted(w.run.cache_dir) << " --loop-parts " << w.settings.loop_parts
    << " --tiles " << w.settings.export_parts << " --tile-size " << w.settings.tile_cell_m
    << " --crs " << o.valueOr("crs", "utm") << " --stride " << w.settings.map.scan_stride
    << " --quiet";
  return a.str();
}

int submitToSlurm(const Workflow& w, const Options& o, const std::string& workflow_dir) {
  pipeline::SlurmSettings slurm;
  std::error_code ec;
  slurm.cli = fs::read_symlink("/proc/self/exe", ec).string();
  slurm.partition = o.valueOr("partition", "");
  slurm.account = o.valueOr("account", "");
  slurm.solve_cpus = int(o.integerOr("solve-cpus", 2));
  slurm.step_arguments = stepArguments(w, o);
  const auto jobs = pipeline::slurmJobs(w.run, w.steps, slurm, workflow_dir);
  if (jobs.empty()) {
    std::printf("nothing to submit: every step's output is in the cache; the map is in %s\n",
                w.out.c_str());
    return 0;
  }
  auto submit = pipeline::writeSlurmWorkflow(jobs, workflow_dir);
  if (!submit) {
    std::fprintf(stderr, "batch: %s\n", submit.error().describe().c_str());
    return 1;
  }
  for (const auto& job : jobs)
    std::printf("%s/%s: %s, %zu task(s)\n", workflow_dir.c_str(), job.file.c_str(),
                pipeline::stepName(job.kind), job.indices.size());
  if (!o.has("submit")) {
    std::printf("submit with: bash %s\n", submit->c_str());
    return 0;
  }
  const std::string command = "bash " + pipeline::shellQuoted(*submit) + " 2>&1";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    std::fprintf(stderr, "batch: cannot run %s\n", submit->c_str());
    return 1;
  }
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) std::printf("submitted %s", line);
  if (::pclose(pipe) != 0) {
    std::fprintf(stderr, "batch: sbatch failed (is Slurm reachable? SLURM_CONF?)\n");
    return 1;
  }
  return 0;
}

}  // namespace

int prepareCommand(const Options& o) {
  return stepCommand("prepare", StepKind::Prepare, o);
}
int verifyLoopsCommand(const Options& o) {
  return stepCommand("verify-loops", StepKind::VerifyLoops, o);
}
int solveCommand(const Options& o) {
  return stepCommand("solve", StepKind::Solve, o);
}
int exportTileCommand(const Options& o) {
  return stepCommand("export", StepKind::Export, o);
}
int mergeTilesCommand(const Options& o) {
  return stepCommand("merge-tiles", StepKind::Merge, o);
}

int batchCommand(const Options& o) {
  auto w = openWorkflow(o);
  if (!w) {
    std::fprintf(stderr, "batch: %s\n", w.error().c_str());
    return 2;
  }
  const std::string workflow_dir = w->out + "/workflow";
  if (o.has("status")) return printStatus(*w, workflow_dir);
  const std::string engine = o.valueOr("engine", "local");
  if (engine == "slurm") return submitToSlurm(*w, o, workflow_dir);
  if (engine != "local") {
    std::fprintf(stderr, "batch: --engine %s: local or slurm\n", engine.c_str());
    return 2;
  }
  // The same graph of steps, one after the other on this machine.
  size_t ran = 0, cached = 0;
  for (const auto& step : w->steps) {
    if (step.done || w->steps.back().done) {
      ++cached;
      continue;
    }
    if (const int rc = runStep(*w, step, o.has("quiet")); rc != 0) return rc;
    ++ran;
  }
  std::printf("%zu steps run, %zu found in the cache; the map is in %s\n", ran, cached,
              w->out.c_str());
  return 0;
}

}  // namespace umf::cli
