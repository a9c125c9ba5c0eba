#pragma once
// The Parameters tab's labels and help texts in the user's language. The registry
// (core/pipeline/parameters) is Qt-free and holds them in English; these lists carry each one to
// lupdate, and a test fails when a parameter is added without its label or help. A help text
// quoting a default reaches the translator as a template (%1, %2, …) and gets the number from the
// registry.
#include <QString>
#include <vector>

#include "pipeline/parameters.h"

namespace umf::ui {

/// The parameter's label, translated (the English one where the catalogue lacks it).
QString parameterLabel(const pipeline::ParameterSpec& spec);

/// The parameter's help text, translated, with the defaults it quotes filled in.
QString parameterHelp(const pipeline::ParameterSpec& spec);

/// Every label this file hands to the translator, in English.
const std::vector<const char*>& translatableParameterLabels();
/// Every help template this file hands to the translator, in English.
const std::vector<const char*>& translatableParameterHelps();

}  // namespace umf::ui
