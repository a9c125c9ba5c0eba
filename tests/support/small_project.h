#pragma once
// The GUI tests' project: the simulated `small` preset (seed 5, four sessions, no reference
// map) written below a folder, and a project file listing its sessions.
#include <QDir>
#include <QString>
#include <string>

#include "project/project.h"
#include "sim/presets.h"
#include "sim/survey.h"

namespace umf::test {

/// Simulates into `folder`/survey and writes `folder`/small.umf.json; returns the project
/// file's path, or sets `error` and returns an empty string.
inline QString makeSmallProject(const QString& folder, std::string& error) {
  sim::SurveyOptions options;
  options.seed = 5, options.sessions = 4, options.write_reference_map = false;
  auto survey =
      sim::simulateSurvey(*sim::preset("small"), options, folder.toStdString() + "/survey");
  if (!survey) return error = survey.error().describe(), QString();
  project::Project p;
  p.name = "small";
  for (const auto& s : survey->sessions)
    p.sessions.push_back({s.folder, s.id, true, 0, false, false, ""});
  const QString path = QDir(folder).filePath(QStringLiteral("small.umf.json"));
  if (auto saved = project::saveProject(p, path.toStdString()); !saved)
    return error = saved.error().describe(), QString();
  return path;
}

}  // namespace umf::test
