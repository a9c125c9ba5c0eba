#include "cli_commands.h"

#include <chrono>
#include <cstdlib>
#include <map>

#include "cli_options.h"
#include "sim/presets.h"
#include "sim/survey.h"

namespace umf::cli {

void printUsage(std::FILE* out) {
  std::fprintf(out,
               "usage: uav-mapfusion-cli <command> [options]\n"
               "\n"
               "commands:\n"
               "  presets                          list the simulator presets\n"
               "  simulate --preset NAME [--seed N] [--sessions K] --out DIR\n"
               "                                   write a simulated multi-session survey\n"
               "  --version                        versions of the engine's libraries\n");
}

namespace {

int listPresets(const Options&) {
  for (const auto& name : sim::presetNames()) {
    const auto p = sim::preset(name);
    std::printf("%-11s %s\n", name.c_str(), p->character.c_str());
  }
  return 0;
}

int simulate(const Options& options) {
  const auto out = options.value("out");
  if (!out) {
    std::fprintf(stderr, "simulate: --out DIR is required\n");
    return 2;
  }
  auto preset = sim::preset(options.valueOr("preset", "small"));
  if (!preset) {
    std::fprintf(stderr, "simulate: %s\n", preset.error().describe().c_str());
    return 2;
  }
  sim::SurveyOptions survey;
  survey.seed = uint32_t(std::stoul(options.valueOr("seed", "1")));
  survey.sessions = std::stoi(options.valueOr("sessions", "0"));
  const bool quiet = options.has("quiet");
  ProgressSink progress([quiet](double fraction, const std::string& message) {
    if (!quiet) std::fprintf(stderr, "\r[%3d%%] %-60s", int(fraction * 100), message.c_str());
  });
  auto result = sim::simulateSurvey(*preset, survey, *out, progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!result) {
    std::fprintf(stderr, "simulate: %s\n", result.error().describe().c_str());
    return 1;
  }
  std::printf("preset %s, seed %u: %zu sessions in %.1f s -> %s\n", preset->name.c_str(),
              survey.seed, result->sessions.size(), result->seconds, out->c_str());
  std::printf("%-10s %6s %10s %6s %9s %12s %12s %12s\n", "session", "scans", "points", "rtk",
              "path_m", "raw_ate_m", "raw_ate_max", "rtk_offset_s");
  for (const auto& s : result->sessions)
    std::printf("%-10s %6zu %10zu %6zu %9.1f %12.3f %12.3f %12.4f\n", s.name.c_str(), s.scans,
                s.points, s.rtk_samples, s.path_length_m, s.raw_ate_m, s.raw_ate_max_m,
                s.rtk_time_offset_s);
  return 0;
}

}  // namespace

int runCommand(const std::string& command, const std::vector<std::string>& args) {
  const std::map<std::string, int (*)(const Options&)> commands = {
      {"presets", &listPresets},
      {"simulate", &simulate},
  };
  auto it = commands.find(command);
  if (it == commands.end()) {
    std::fprintf(stderr, "uav-mapfusion-cli: unknown command '%s'\n", command.c_str());
    printUsage(stderr);
    return 2;
  }
  auto options = parseOptions(args);
  if (!options) {
    std::fprintf(stderr, "uav-mapfusion-cli %s: %s\n", command.c_str(), options.error().c_str());
    return 2;
  }
  return it->second(*options);
}

}  // namespace umf::cli
