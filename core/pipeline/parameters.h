#pragma once
// The parameters a user may change, with their meaning, bounds and the stage whose result
// they invalidate, and the translation between the project file (stage -> name -> value,
// only values that differ from the defaults) and RunOptions. One table serves the GUI's
// parameter editor, the CLI and the project file, so a name means the same thing everywhere.
#include <functional>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/session.h"
#include "pipeline/run.h"
#include "project/project.h"

namespace umf::pipeline {

struct ParameterSpec {
  std::string group;  ///< the project file's stage key: scene_graph, rtk, coarse, fine
  std::string name;
  std::string label, unit;
  std::string help;           ///< the help text in English, defaults filled in
  std::string help_template;  ///< the same with %1, %2, … where `help_args` go (translatable)
  std::vector<std::string> help_args;  ///< the defaults the help quotes, formatted
  Stage stage = Stage::SceneGraph;     ///< the first stage a change invalidates
  bool flag = false;                   ///< a yes/no parameter (else a number)
  bool integer = false;
  double min = 0.0, max = 0.0;  ///< numbers: the accepted range
  std::function<double&(RunOptions&)> number;
  std::function<bool&(RunOptions&)> boolean;
  std::function<int&(RunOptions&)> whole;  ///< integer parameters
};

const std::vector<ParameterSpec>& parameterSpecs();
const ParameterSpec* findParameter(const std::string& group, const std::string& name);

/// The value a parameter has in `options` (flags as 0 / 1).
double parameterValue(const ParameterSpec& spec, const RunOptions& options);
/// Empty when `value` is acceptable for `spec`, else why not.
std::string checkParameter(const ParameterSpec& spec, double value);

/// Writes the project's parameters into `options`; an unknown name or a value out of range is
/// an error naming it (the project file was edited by hand or by a newer version).
Expected<void> applyParameters(const project::Parameters& parameters, RunOptions& options);

/// RunOptions for a project's sessions: its parameters, ENU origin and loop decisions (by
/// session id, matched to the indices of `sessions`).
/// How to import the project's sessions: the height reference and geoid separation that RTK
/// sources carrying either (DJI ROS bags: mean sea level) use. The GUI and the CLI both use it.
io::ImportOptions importOptionsFor(const project::Project& project);

Expected<RunOptions> runOptionsFor(const project::Project& project,
                                   const std::vector<io::Session>& sessions);

/// The loop decisions as scene-graph overrides (decisions about absent sessions are skipped).
std::vector<graph::LoopOverride> loopOverrides(const project::Project& project,
                                               const std::vector<io::Session>& sessions);

/// The manual loops the user added (AddManual decisions).
std::vector<ManualLoop> manualLoops(const project::Project& project,
                                    const std::vector<io::Session>& sessions);

}  // namespace umf::pipeline
