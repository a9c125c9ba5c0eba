#include "cli_support.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "eval/ground_truth.h"
#include "eval/trajectory_eval.h"
#include "io/pcd.h"
#include "io/tum.h"
#include "pipeline/parameters.h"
#include "sim/presets.h"
#include "sim/survey.h"

namespace umf::cli {

tl::expected<std::vector<io::Session>, std::string> loadSessions(
    const std::vector<std::string>& folders, const io::ImportOptions& import,
    const std::vector<int>& ids) {
  std::vector<io::Session> sessions;
  for (size_t k = 0; k < folders.size(); ++k) {
    auto s = io::loadSession(folders[k], import);
    if (!s) return tl::unexpected(s.error().describe());
    if (k < ids.size()) s->info.id = ids[k];
    if (s->info.id == 0) s->info.id = int(sessions.size()) + 1;
    for (const auto& w : s->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    sessions.push_back(std::move(*s));
  }
  std::vector<std::string> warnings;
  if (auto ok = io::checkSessionSet(sessions, warnings); !ok)
    return tl::unexpected(ok.error().describe());
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return sessions;
}

ProgressSink terminalProgress(bool quiet, const std::string& prefix) {
  return ProgressSink([quiet, prefix](double fraction, const std::string& message) {
    if (quiet) return;
    const int width = 24, filled = int(fraction * width + 0.5);
    std::fprintf(stderr, "\r%s[%s%s] %3d%% %-48.48s", prefix.c_str(),
                 std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), '.').c_str(), int(fraction * 100),
                 message.c_str());
    if (fraction >= 1.0) std::fprintf(stderr, "\n");
  });
}

namespace {

// The session folders of a survey folder, sorted by name.
std::vector<std::string> sessionFoldersIn(const std::filesystem::path& dir) {
  std::vector<std::string> folders;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_directory()) folders.push_back(entry.path().string());
  std::sort(folders.begin(), folders.end());
  return folders;
}

}  // namespace

tl::expected<std::vector<std::string>, std::string> presetSessions(const std::string& name,
                                                                   uint32_t seed, bool quiet) {
  if (std::filesystem::is_directory(name)) return sessionFoldersIn(name);
  auto preset = sim::preset(name);
  if (!preset) return tl::unexpected(preset.error().describe());
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path cache =
      xdg ? std::filesystem::path(xdg) : std::filesystem::path(home ? home : "/tmp") / ".cache";
  const auto dir = cache / "uav-mapfusion" / "presets" / (name + "-seed" + std::to_string(seed));
  const auto marker = dir / "complete";
  if (!std::filesystem::exists(marker)) {
    std::filesystem::remove_all(dir);
    sim::SurveyOptions options;
    options.seed = seed;
    auto progress = terminalProgress(quiet, "simulate " + name + " ");
    auto result = sim::simulateSurvey(*preset, options, dir.string(), progress);
    if (!result) return tl::unexpected(result.error().describe());
    std::ofstream(marker) << "simulated\n";
  }
  return sessionFoldersIn(dir);
}

tl::expected<std::vector<Trajectory>, std::string> readRunPoses(
    const std::vector<io::Session>& sessions, const std::string& dir) {
  std::vector<Trajectory> poses;
  for (const auto& s : sessions) {
    auto t = io::readTum(dir + "/" + io::safeFileName(s.info.name) + ".txt");
    if (!t) return tl::unexpected(t.error().describe());
    poses.push_back(std::move(*t));
  }
  return poses;
}

tl::expected<void, std::string> applySetOption(const Options& cli, pipeline::RunOptions& options) {
  const auto list = cli.value("set");
  if (!list) return {};
  return applySetList(*list, options);
}

tl::expected<void, std::string> applyFormatsOption(const Options& cli, const std::string& fallback,
                                                   exporter::MapExportOptions& map) {
  const std::string list = cli.valueOr("formats", fallback);
  map.write_las = map.write_ply = false;
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, end - start);
    if (name == "las")
      map.write_las = true;
    else if (name == "ply")
      map.write_ply = true;
    else
      return tl::unexpected("--formats: unknown map format '" + name + "' (known: las, ply)");
    start = end + 1;
  }
  return {};
}

tl::expected<void, std::string> applySetList(const std::string& text_list,
                                             pipeline::RunOptions& options) {
  const std::string* list = &text_list;
  project::Parameters parameters;
  size_t start = 0;
  while (start <= list->size()) {
    const size_t comma = std::min(list->find(',', start), list->size());
    const std::string entry = list->substr(start, comma - start);
    start = comma + 1;
    if (entry.empty()) continue;
    const size_t dot = entry.find('.'), equals = entry.find('=');
    if (dot == std::string::npos || equals == std::string::npos || dot > equals)
      return tl::unexpected("--set " + entry + ": expected group.name=value");
    const std::string group = entry.substr(0, dot), name = entry.substr(dot + 1, equals - dot - 1);
    const std::string text = entry.substr(equals + 1);
    const pipeline::ParameterSpec* spec = pipeline::findParameter(group, name);
    if (!spec) return tl::unexpected("--set " + entry + ": no parameter " + group + "." + name);
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (spec->flag && (text == "true" || text == "false"))
      parameters[group][name] = text == "true";
    else if (end && *end == '\0' && !text.empty())
      parameters[group][name] =
          spec->flag ? project::ParameterValue(value != 0.0) : project::ParameterValue(value);
    else
      return tl::unexpected("--set " + entry + ": " + text + " is not a number");
  }
  if (auto ok = pipeline::applyParameters(parameters, options); !ok)
    return tl::unexpected("--set: " + ok.error().message);
  return {};
}

}  // namespace umf::cli
