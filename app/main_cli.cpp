// uav-mapfusion-cli: the headless front end of the same engine.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli_commands.h"
#include "common/memory.h"
#include "common/versions.h"

namespace {

int dispatch(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    umf::cli::printUsage(stdout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::printf("uav-mapfusion-cli %s\n", umf::projectVersion().c_str());
    for (const auto& [name, version] : umf::coreLibraryVersions())
      std::printf("  %s %s\n", name.c_str(), version.c_str());
    return 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  return umf::cli::runCommand(command, args);
}

}  // namespace

// The exception barrier: core reports expected failures as values, and whatever slips through
// (a library that throws, std::bad_alloc) becomes one line and exit status 1, never terminate.
int main(int argc, char** argv) {
  umf::keepFreedMemoryForReuse();
  try {
    return dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uav-mapfusion-cli: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "uav-mapfusion-cli: internal error (unknown exception)\n");
  }
  return 1;
}
