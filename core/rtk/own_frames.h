#pragma once
// Each session's RTK aligned in its own odometry frame — the clock offset, the GP and its
// per-scan predictions, the rigid RTK-to-odometry fit — computed once per project and
// parameters. The scene graph's RTK prior and proposals read it, and the RTK stage only moves
// it into the scene's root frame (reframeRtk); no stage aligns a session's RTK twice.
#include <vector>

#include "common/progress.h"
#include "io/session.h"
#include "rtk/time_alignment.h"

namespace umf::rtk {

struct OwnFrameRtk {
  /// Per session; ok = false without RTK or where the alignment failed (its message says why).
  std::vector<SessionRtkResult> sessions;
  TimeAlignmentConfig config;
  io::Geodetic origin;           ///< the ENU frame of the predictions
  bool computed = false;         ///< false: not computed (no origin, LiDAR-only, …)
  std::vector<bool> from_cache;  ///< per session: read from a result cache, not computed

  /// Computed with this configuration in this ENU frame, for `count` sessions.
  bool matches(const TimeAlignmentConfig& config, const io::Geodetic& origin, size_t count) const;
};

/// The sessions aligned in parallel in the ENU frame of `origin`; a session whose `known`
/// result is ok (a cache's hit) is taken as it is. Cancel stops the sessions not yet done
/// (their results stay ok = false).
OwnFrameRtk alignOwnFrames(const std::vector<io::Session>& sessions, const io::Geodetic& origin,
                           const TimeAlignmentConfig& config, const ProgressSink& cancel,
                           std::vector<SessionRtkResult> known = {});

}  // namespace umf::rtk
