#pragma once
// On-disk cache of a session's RTK alignment, keyed by a hash of everything it depends on
// (the session's pose and RTK files, the project origin, the configuration), so that
// re-opening a project does not recompute DTW, the GP fit or the refinement. Only the
// per-scan predictions, which are cheap given θ and Δt, are rebuilt on a hit.
#include <optional>
#include <string>

#include "common/progress.h"
#include "io/session.h"
#include "rtk/own_frames.h"
#include "rtk/time_alignment.h"

namespace umf::pipeline {

/// A file's size and modification time ("-" when absent): what a cache key reads of an input
/// too large to hash.
std::string fileStamp(const std::string& path);

std::string rtkCacheKey(const io::Session& session, const io::Geodetic& origin,
                        const rtk::TimeAlignmentConfig& config);

void saveRtkCache(const std::string& path, const std::string& key,
                  const rtk::SessionRtkResult& result);

/// The cached result when the file exists and its key matches; predictions rebuilt.
std::optional<rtk::SessionRtkResult> loadRtkCache(const std::string& path, const std::string& key,
                                                  const io::Session& session,
                                                  const io::EnuFrame& frame,
                                                  const rtk::TimeAlignmentConfig& config);

/// The cache file of session `session_id` in `cache_dir`.
std::string rtkCachePath(const std::string& cache_dir, int session_id);

/// rtk::alignOwnFrames with each session's result read from `cache_dir` when its key matches
/// and written there when computed; an empty `cache_dir`: no cache. `keys` (when given) gets
/// each session's cache key.
rtk::OwnFrameRtk alignOwnFramesCached(const std::vector<io::Session>& sessions,
                                      const io::Geodetic& origin,
                                      const rtk::TimeAlignmentConfig& config,
                                      const std::string& cache_dir, const ProgressSink& progress,
                                      std::vector<std::string>* keys = nullptr);

}  // namespace umf::pipeline
