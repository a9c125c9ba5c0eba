#pragma once
// The scene graph judged against the simulator's truth (`bench-loops`): loop precision and
// recall after ICP and after RANSAC, every loop's scores with its true error, the sessions'
// mutual offset where they meet (raw, rigid root frame, refined) against the RTK-only
// georeference, connectivity, and retrieval time against database size (`bench-retrieval`).
#include <nlohmann/json.hpp>
#include <vector>

#include "common/progress.h"
#include "graph/scene_graph.h"
#include "io/session.h"
#include "place/btc.h"

namespace umf::pipeline {

/// The scene graph of `sessions` (with ground_truth/) built with `config` and scored; a JSON
/// row (docs/benchmarks.md), or {"error": …}.
nlohmann::json judgeSceneGraph(const std::vector<io::Session>& sessions,
                               const graph::SceneGraphConfig& config,
                               ProgressSink& progress = nullProgress());

/// Query time per size of a database built from `pool` (shuffled with a fixed seed; up to 40
/// held-out queries), from 1/32 of it to all, and the log-log slope of time over size (1:
/// linear growth, towards 0: logarithmic).
nlohmann::json pooledRetrievalGrowth(std::vector<place::BtcDescriptor> pool,
                                     const place::BtcConfig& config);

}  // namespace umf::pipeline
