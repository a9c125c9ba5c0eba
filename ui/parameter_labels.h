#pragma once
// The Parameters tab's labels in the user's language. The registry (core/pipeline/parameters)
// is Qt-free and holds them in English; this list carries each one to lupdate, and a test
// fails when a parameter is added without it.
#include <QString>
#include <vector>

#include "pipeline/parameters.h"

namespace umf::ui {

/// The parameter's label, translated (the English one where the catalogue lacks it).
QString parameterLabel(const pipeline::ParameterSpec& spec);

/// Every label this file hands to the translator, in English.
const std::vector<const char*>& translatableParameterLabels();

}  // namespace umf::ui
