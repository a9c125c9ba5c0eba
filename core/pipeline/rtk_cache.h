#pragma once
// On-disk cache of a session's RTK alignment, keyed by a hash of everything it depends on
// (the session's pose and RTK files, the project origin, the configuration), so that
// re-opening a project does not recompute DTW, the GP fit or the refinement. Only the
// per-scan predictions, which are cheap given θ and Δt, are rebuilt on a hit.
#include <optional>
#include <string>

#include "io/session.h"
#include "rtk/time_alignment.h"

namespace umf::pipeline {

std::string rtkCacheKey(const io::Session& session, const io::Geodetic& origin,
                        const rtk::TimeAlignmentConfig& config);

void saveRtkCache(const std::string& path, const std::string& key,
                  const rtk::SessionRtkResult& result);

/// The cached result when the file exists and its key matches; predictions rebuilt.
std::optional<rtk::SessionRtkResult> loadRtkCache(const std::string& path, const std::string& key,
                                                  const io::Session& session,
                                                  const io::EnuFrame& frame,
                                                  const rtk::TimeAlignmentConfig& config);

}  // namespace umf::pipeline
