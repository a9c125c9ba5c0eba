#pragma once
// Helpers shared by the CLI's commands.
#include <string>
#include <tl/expected.hpp>
#include <vector>

#include "cli_options.h"
#include "common/memory.h"
#include "common/progress.h"
#include "export/map_export.h"
#include "io/session.h"
#include "pipeline/run.h"

namespace umf::cli {

/// Loads the session folders, assigning ids in order where session.json gives none.
tl::expected<std::vector<io::Session>, std::string> loadSessions(
    const std::vector<std::string>& folders, const io::ImportOptions& import = {},
    const std::vector<int>& ids = {});

/// A terminal progress bar on stderr (nothing when quiet).
ProgressSink terminalProgress(bool quiet, const std::string& prefix = "");

/// The session folders of a simulated preset, simulated into a cache folder on first use.
tl::expected<std::vector<std::string>, std::string> presetSessions(const std::string& preset,
                                                                   uint32_t seed, bool quiet);

/// Applies `--set group.name=value[,group.name=value…]` (the parameter registry's names, as in
/// the project file and the GUI's parameter tab) to `options`; an error names the bad entry.
tl::expected<void, std::string> applySetOption(const Options& cli, pipeline::RunOptions& options);
/// The same for the list itself ("group.name=value,group.name=value").
tl::expected<void, std::string> applySetList(const std::string& list,
                                             pipeline::RunOptions& options);

/// `--formats las,ply` (any of them, comma-separated) into the map options; without the option
/// the map gets `fallback` ("las" for run, "las,ply" for export). An unknown name is an error.
tl::expected<void, std::string> applyFormatsOption(const Options& cli, const std::string& fallback,
                                                   exporter::MapExportOptions& map);

/// The simulator's truth of the sessions, in the project ENU frame.
/// A run's optimised poses, `<dir>/<safe session name>.txt` (TUM) as the run wrote them, one
/// trajectory per session in order; an error names the file.
tl::expected<std::vector<Trajectory>, std::string> readRunPoses(
    const std::vector<io::Session>& sessions, const std::string& dir);

int benchLoopsCommand(const Options& options);
int benchRetrievalCommand(const Options& options);
int runPipelineCommand(const Options& options);
int evalCommand(const Options& options);
int checkpointsCommand(const Options& options);
int reportCommand(const Options& options);
int ablationCommand(const Options& options);
int robustnessCommand(const Options& options);
int benchCancelCommand(const Options& options);
// The cluster workflow (cli_workflow.cpp).
int prepareCommand(const Options& options);
int verifyLoopsCommand(const Options& options);
int solveCommand(const Options& options);
int exportTileCommand(const Options& options);
int mergeTilesCommand(const Options& options);
int batchCommand(const Options& options);

}  // namespace umf::cli
