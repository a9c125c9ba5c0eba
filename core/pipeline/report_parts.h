#pragma once
// Pieces of report.json that other JSON writers (the ablation, bench-loops) reuse, so that a
// field has one name and one meaning everywhere: an optimisation step (ok, message, cost,
// iterations, planes, thickness, per-factor-type statistics) and a loop's scores. Kept out of
// report_json.h so that only the writers of JSON include nlohmann/json.
#include <nlohmann/json.hpp>

#include "graph/loops.h"
#include "optim/pose_graph.h"

namespace umf::pipeline {

nlohmann::json stepJson(const optim::StepResult& step);

/// The loop's kind, verdict and the score of every verification stage; the caller adds how it
/// names the keyframes (report.json: session ids and times; bench-loops: indices and truth).
nlohmann::json loopScoresJson(const graph::Loop& loop);

}  // namespace umf::pipeline
