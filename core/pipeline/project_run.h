#pragma once
// A project file read for a headless run: its sessions imported (with the project's height
// reference and ids), its parameters, origin and decisions as RunOptions, and the folder
// where its stage results are cached. `run`, the cluster workflow's steps and the tests read
// a project through here, so that they all run the same thing.
#include <string>
#include <vector>

#include "common/error.h"
#include "io/session.h"
#include "pipeline/run.h"
#include "project/project.h"

namespace umf::pipeline {

struct ProjectRun {
  std::string path;  ///< the project file
  project::Project project;
  std::vector<io::Session> sessions;  ///< in the project's order, with its ids
  RunOptions options;                 ///< parameters, origin, loop decisions, rtk_cache_dir
  std::string cache_dir;              ///< the project's `.umf-cache`, or the one given
  std::vector<std::string> warnings;  ///< from the import, for the caller to show
};

/// Reads `project_path` and imports its sessions; `cache_dir` empty: the project's own
/// `.umf-cache` beside it. A missing or malformed session is an error naming it.
Expected<ProjectRun> loadProjectRun(const std::string& project_path,
                                    const std::string& cache_dir = {});

}  // namespace umf::pipeline
