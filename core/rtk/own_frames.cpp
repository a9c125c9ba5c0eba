#include "rtk/own_frames.h"

#include <oneapi/tbb/parallel_for.h>

namespace umf::rtk {

bool OwnFrameRtk::matches(const TimeAlignmentConfig& c, const io::Geodetic& o, size_t count) const {
  return computed && sessions.size() == count && config == c && origin.lat_deg == o.lat_deg &&
         origin.lon_deg == o.lon_deg && origin.alt_m == o.alt_m;
}

OwnFrameRtk alignOwnFrames(const std::vector<io::Session>& sessions, const io::Geodetic& origin,
                           const TimeAlignmentConfig& config, const ProgressSink& cancel,
                           std::vector<SessionRtkResult> known) {
  OwnFrameRtk out;
  out.config = config, out.origin = origin, out.computed = true;
  out.sessions.resize(sessions.size());
  out.from_cache.assign(sessions.size(), false);
  const io::EnuFrame frame(origin);
  oneapi::tbb::parallel_for(size_t(0), sessions.size(), [&](size_t s) {
    if (s < known.size() && known[s].ok) {
      out.sessions[s] = std::move(known[s]), out.from_cache[s] = true;
      return;
    }
    if (!sessions[s].hasRtk() || cancel.cancelled()) return;
    // Its own sink (the sessions run in parallel): reports stay quiet, Cancel reaches it.
    ProgressSink quiet = cancel.silentChild();
    out.sessions[s] = alignSessionRtk({sessions[s].info.name, sessions[s].poses, sessions[s].rtk},
                                      frame, config, quiet);
  });
  return out;
}

}  // namespace umf::rtk
