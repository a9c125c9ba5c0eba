#pragma once
// One optimisation step as report.json writes it (ok, message, cost, iterations, planes,
// thickness, per-factor-type statistics); kept out of run.h so that only the writers of JSON
// include nlohmann/json.
#include <nlohmann/json.hpp>

#include "optim/pose_graph.h"

namespace umf::pipeline {

nlohmann::json stepJson(const optim::StepResult& step);

}  // namespace umf::pipeline
