#include "common/stage_timing.h"

#include <time.h>

#include <cstdio>

#include "common/memory.h"

namespace umf {

double processCpuSeconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0) return 0.0;
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

StageClock::StageClock() : wall0_(std::chrono::steady_clock::now()), cpu0_(processCpuSeconds()) {}

double StageClock::wallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
}

StageTiming StageClock::stop(std::string name, double items, std::string unit) const {
  StageTiming t;
  t.name = std::move(name);
  t.wall_s = wallSeconds();
  t.cpu_s = processCpuSeconds() - cpu0_;
  t.items = items;
  t.unit = std::move(unit);
  t.rss_mb = currentRssMb();
  t.peak_rss_mb = peakRssMb();
  return t;
}

StageTiming threadSummed(std::string name, double thread_s, double items, std::string unit) {
  StageTiming t;
  t.name = std::move(name);
  t.wall_s = t.cpu_s = thread_s;
  t.items = items;
  t.unit = std::move(unit);
  t.summed_over_threads = true;
  return t;
}

std::string formatTimingTable(const StageTimings& timings) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-48s %9s %9s %8s %8s %12s %-10s %12s\n", "stage", "wall s",
                "CPU s", "CPU/wall", "peak MB", "items", "unit", "items/s");
  out += line;
  for (const auto& t : timings) {
    const std::string name = t.summed_over_threads ? "  " + t.name + " (thread sum)" : t.name;
    if (t.summed_over_threads)
      std::snprintf(line, sizeof line, "%-48s %9.3f %9s %8s %8s", name.c_str(), t.wall_s, "", "",
                    "");
    else
      std::snprintf(line, sizeof line, "%-48s %9.3f %9.3f %8.2f %8.0f", name.c_str(), t.wall_s,
                    t.cpu_s, t.parallelism(), t.peak_rss_mb);
    out += line;
    if (t.items > 0.0)
      std::snprintf(line, sizeof line, " %12.0f %-10s %12.1f\n", t.items, t.unit.c_str(),
                    t.itemsPerSecond());
    else
      std::snprintf(line, sizeof line, "\n");
    out += line;
  }
  return out;
}

}  // namespace umf
