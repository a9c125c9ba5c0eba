#include "cli_commands.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cstdlib>
#include <map>

#include "cli_options.h"
#include "export/map_export.h"
#include "io/session.h"
#include "io/tum.h"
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
               "  export <session folders...> --out DIR [--poses truth|odometry] [--crs utm|enu]\n"
               "         [--stride N] [--per-session] [--no-ply] [--no-las]\n"
               "                                   write the map placed with the given poses\n"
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

// Loads the session folders, assigning ids in order where session.json gives none.
tl::expected<std::vector<io::Session>, std::string> loadSessions(const std::vector<std::string>& folders) {
  std::vector<io::Session> sessions;
  for (const auto& folder : folders) {
    auto s = io::loadSession(folder);
    if (!s) return tl::unexpected(s.error().describe());
    if (s->info.id == 0) s->info.id = int(sessions.size()) + 1;
    for (const auto& w : s->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    sessions.push_back(std::move(*s));
  }
  return sessions;
}

int exportMapCommand(const Options& options) {
  const auto out = options.value("out");
  if (!out || options.positional.empty()) {
    std::fprintf(stderr, "export: session folders and --out DIR are required\n");
    return 2;
  }
  auto sessions = loadSessions(options.positional);
  if (!sessions) {
    std::fprintf(stderr, "export: %s\n", sessions.error().c_str());
    return 1;
  }
  const bool truth = options.valueOr("poses", "truth") == "truth";
  std::optional<io::Geodetic> origin;
  std::vector<exporter::SessionMapInput> inputs;
  for (const auto& s : *sessions) {
    exporter::SessionMapInput in;
    in.session = &s;
    if (truth) {
      auto poses = io::readTum(s.folder + "/ground_truth/poses.txt");
      if (!poses) {
        std::fprintf(stderr, "export: %s\n", poses.error().describe().c_str());
        return 1;
      }
      in.poses_enu = std::move(*poses);
      std::ifstream truth_file(s.folder + "/ground_truth/truth.json");
      try {
        const auto j = nlohmann::json::parse(truth_file);
        origin = io::Geodetic{j.at("enu_origin")[0], j.at("enu_origin")[1], j.at("enu_origin")[2]};
        in.time_offset_s = j.at("rtk_time_offset_s");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "export: %s/ground_truth/truth.json: %s\n", s.folder.c_str(), e.what());
        return 1;
      }
    } else {
      in.poses_enu = s.poses;
    }
    inputs.push_back(std::move(in));
  }
  if (!origin) origin = io::defaultProjectOrigin(*sessions);
  if (!origin) {
    std::fprintf(stderr, "export: no RTK and no enu_origin: cannot georeference\n");
    return 1;
  }
  exporter::MapExportOptions mo;
  mo.crs = options.valueOr("crs", "utm") == "enu" ? exporter::CrsChoice::LocalEnu : exporter::CrsChoice::Utm;
  mo.per_session = options.has("per-session");
  mo.write_ply = !options.has("no-ply");
  mo.write_las = !options.has("no-las");
  mo.scan_stride = std::stoi(options.valueOr("stride", "1"));
  std::filesystem::create_directories(*out);
  const bool quiet = options.has("quiet");
  ProgressSink progress([quiet](double fraction, const std::string& message) {
    if (!quiet) std::fprintf(stderr, "\r[%3d%%] %-50s", int(fraction * 100), message.c_str());
  });
  const auto started = std::chrono::steady_clock::now();
  auto result = exporter::exportMap(inputs, io::EnuFrame(*origin), mo, *out + "/map", progress);
  if (!quiet) std::fprintf(stderr, "\n");
  if (!result) {
    std::fprintf(stderr, "export: %s\n", result.error().describe().c_str());
    return 1;
  }
  std::printf("exported %llu points in %.1f s, CRS %s\n", (unsigned long long)result->points,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
              result->crs_name.c_str());
  for (const auto& f : result->files) std::printf("  %s\n", f.c_str());
  return 0;
}

}  // namespace

int runCommand(const std::string& command, const std::vector<std::string>& args) {
  const std::map<std::string, int (*)(const Options&)> commands = {
      {"presets", &listPresets},
      {"simulate", &simulate},
      {"export", &exportMapCommand},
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
