#pragma once
// Wall and CPU time of the pipeline's stages and sub-stages with their item counts: the run's
// own timing report (report.json "stage_timings", the CLI's table after `run`, the GUI's log).
#include <chrono>
#include <string>
#include <vector>

namespace umf {

struct StageTiming {
  std::string name;  ///< "scene_graph/retrieval": stage, then sub-stage
  double wall_s = 0.0;
  /// Process CPU time (all threads) over the same interval. For a part timed inside a parallel
  /// loop (`summed_over_threads`): the threads' summed time, and wall_s is that sum too.
  double cpu_s = 0.0;
  double items = 0.0;
  std::string unit;  ///< what the items are: "scans", "queries", "points"
  bool summed_over_threads = false;
  /// Memory at the interval's end (0 for a part summed over threads): the process's resident
  /// set then, and its peak so far — the first entry whose peak jumps is where memory went.
  double rss_mb = 0.0, peak_rss_mb = 0.0;

  double itemsPerSecond() const { return wall_s > 0.0 ? items / wall_s : 0.0; }
  /// Cores kept busy: CPU time ÷ wall time (1 for a part summed over threads).
  double parallelism() const { return wall_s > 0.0 ? cpu_s / wall_s : 0.0; }
};

using StageTimings = std::vector<StageTiming>;

/// CPU seconds this process has used, all threads together.
double processCpuSeconds();

/// Wall seconds since `t0`.
inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Starts when constructed; `stop` gives the interval since then as a StageTiming.
class StageClock {
 public:
  StageClock();
  StageTiming stop(std::string name, double items = 0.0, std::string unit = {}) const;
  double wallSeconds() const;

 private:
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

/// A part measured as the sum of its threads' times inside a parallel loop.
StageTiming threadSummed(std::string name, double thread_s, double items, std::string unit);

/// The table the CLI prints and the GUI logs: one line per entry, wall, CPU, CPU ÷ wall,
/// items and items per second; parts summed over threads are indented and marked.
std::string formatTimingTable(const StageTimings& timings);

}  // namespace umf
