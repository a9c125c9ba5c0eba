#pragma once
// The scene graph's intermediate results as bytes, for the workflow's cache: one session's
// keyframes (poses, voxelised submap, BTC descriptor) from `prepare`, and one slice of the
// verified loops from `verify-loops`. Exact round trips (doubles as their bits), so a
// workflow that reads them gives the same scene graph as a run that never wrote them. Every
// count and index is checked on reading; a damaged file is an error naming it.
#include <string>

#include "common/error.h"
#include "graph/keyframes.h"
#include "graph/loops.h"

namespace umf::graph {

std::string encodeKeyframes(const KeyframeSet& keyframes);
/// `source`: the file named in errors.
Expected<KeyframeSet> decodeKeyframes(const std::string& bytes, const std::string& source);

std::string encodeLoops(const LoopDetection& detection);
/// Loops whose keyframe indices are below `keyframe_count`, else an error.
Expected<LoopDetection> decodeLoops(const std::string& bytes, size_t keyframe_count,
                                    const std::string& source);

}  // namespace umf::graph
