#include "cli_commands.h"

#include <chrono>
#include <cstdlib>
#include <map>

#include "cli_options.h"
#include "sim/presets.h"

namespace umf::cli {

void printUsage(std::FILE* out) {
  std::fprintf(out,
               "usage: uav-mapfusion-cli <command> [options]\n"
               "\n"
               "commands:\n"
               "  presets                          list the simulator presets\n"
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

}  // namespace

int runCommand(const std::string& command, const std::vector<std::string>& args) {
  const std::map<std::string, int (*)(const Options&)> commands = {
      {"presets", &listPresets},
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
