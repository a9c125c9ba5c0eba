#pragma once
// The scene graph's expensive parts in the project's cache, where the batch workflow leaves
// them: each session's keyframes (its `prepare` step: one pass over the scans, the voxelised
// submaps and descriptors) and the verified loops in slices (its `verify-loops` steps). Keyed by
// everything they depend on, so that `run` and the GUI, on the same project and parameters,
// take the scene graph a cluster computed instead of computing it again: the cache is the
// hand-over, and the result is the same as computing it here.
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/progress.h"
#include "graph/scene_graph.h"
#include "io/session.h"
#include "pipeline/run.h"
#include "rtk/own_frames.h"

namespace umf::pipeline {

/// Of a session's keyframes: its pose, RTK and description files and every scan (size and
/// modification time), and every keyframe and descriptor setting of `options`.
std::string keyframesKey(const io::Session& session, const RunOptions& options);
std::string keyframesPath(const std::string& cache_dir, const std::string& keyframes_key);

/// Of the loops among keyframes with these keys under the options' retrieval and ICP settings
/// (however many slices computed them).
std::string loopSetKey(const std::vector<std::string>& keyframes_keys, const RunOptions& options);

/// One session's keyframes file (a set of one session).
Expected<graph::KeyframeSet> readSessionKeyframes(const std::string& path);

/// The loop slices' files merged as one detection over all queries gives them.
Expected<graph::LoopDetection> readLoopSlices(const std::vector<std::string>& paths,
                                              size_t keyframe_count);

/// Records in `cache_dir` that the loops of `loop_set_key` are the slice files `paths` (the
/// solve step writes it once it has read them all).
Expected<void> recordLoopSet(const std::string& cache_dir, const std::string& loop_set_key,
                             const std::vector<std::string>& paths);

/// The scene graph of `sessions` under `options` from `cache_dir`, when every session's
/// keyframes and a recorded loop set are there for them; nothing when they are not (compute it
/// as usual), an error when they are there but unreadable.
std::optional<Expected<graph::SceneGraphResult>> cachedSceneGraph(
    const std::vector<io::Session>& sessions, const RunOptions& options,
    const std::string& cache_dir, const rtk::OwnFrameRtk* own_rtk, ProgressSink& progress);

}  // namespace umf::pipeline
