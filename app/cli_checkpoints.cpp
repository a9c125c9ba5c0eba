// `checkpoints`: a map's accuracy against surveyed checkpoints (ASPRS Edition 2 figures).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "eval/checkpoint_json.h"

namespace umf::cli {

int checkpointsCommand(const Options& options) {
  const auto dir = options.value("poses");
  const auto file = options.value("checkpoints");
  if (!dir || !file || options.positional.empty()) {
    std::fprintf(stderr,
                 "checkpoints: session folders, --poses DIR (a run's poses/) and --checkpoints "
                 "FILE are required\n");
    return 2;
  }
  auto sessions = loadSessions(options.positional);
  if (!sessions) {
    std::fprintf(stderr, "checkpoints: %s\n", sessions.error().c_str());
    return 1;
  }
  const auto origin = io::defaultProjectOrigin(*sessions);
  if (!origin) {
    std::fprintf(stderr, "checkpoints: no RTK: the project frame is undefined\n");
    return 1;
  }
  auto points = io::readCheckpointsCsv(*file);
  if (!points) {
    std::fprintf(stderr, "checkpoints: %s\n", points.error().describe().c_str());
    return 1;
  }
  auto run_poses = readRunPoses(*sessions, *dir);
  if (!run_poses) {
    std::fprintf(stderr, "checkpoints: %s\n", run_poses.error().c_str());
    return 1;
  }
  const std::vector<Trajectory>& poses = *run_poses;
  eval::CheckpointConfig config;
  config.scan_stride = std::max(1, std::atoi(options.valueOr("stride", "1").c_str()));
  auto progress = terminalProgress(options.has("quiet"));
  const auto report =
      eval::evaluateCheckpoints(*sessions, poses, *points, io::EnuFrame(*origin), config, progress);
  if (!report) {
    std::fprintf(stderr, "checkpoints: %s\n", report.error().describe().c_str());
    return 1;
  }
  if (options.has("json"))
    std::printf("%s\n", eval::checkpointJson(*report, *file).dump(2).c_str());
  else
    std::printf("%s", eval::checkpointTable(*report).c_str());
  return 0;
}

}  // namespace umf::cli
