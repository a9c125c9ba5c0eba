#include "pipeline/project_run.h"

#include "pipeline/parameters.h"
#include "pipeline/workspace.h"

namespace umf::pipeline {

Expected<ProjectRun> loadProjectRun(const std::string& project_path, const std::string& cache_dir) {
  ProjectRun run;
  run.path = project_path;
  auto project = project::loadProject(project_path);
  if (!project) return tl::unexpected(project.error());
  run.project = std::move(*project);
  const io::ImportOptions import = importOptionsFor(run.project);
  for (const auto& entry : run.project.sessions) {
    auto session = io::loadSession(entry.path, import);
    if (!session) return tl::unexpected(session.error());
    session->info.id = entry.id;
    if (session->info.id == 0) session->info.id = int(run.sessions.size()) + 1;
    run.warnings.insert(run.warnings.end(), session->warnings.begin(), session->warnings.end());
    run.sessions.push_back(std::move(*session));
  }
  if (auto ok = io::checkSessionSet(run.sessions, run.warnings); !ok)
    return tl::unexpected(ok.error());
  auto options = runOptionsFor(run.project, run.sessions);
  if (!options) return tl::unexpected(options.error());
  run.options = std::move(*options);
  run.cache_dir = cache_dir.empty() ? projectCacheDir(project_path) : cache_dir;
  // The own-frame RTK alignment cached where the GUI reads and writes it.
  run.options.rtk_cache_dir = run.cache_dir;
  return run;
}

}  // namespace umf::pipeline
