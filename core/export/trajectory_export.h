#pragma once
// Optimised (or any) trajectories as deliverables: TUM (the input format, project ENU) and
// CSV with the same poses plus WGS84 latitude / longitude / ellipsoidal height per pose.
#include <string>

#include "common/error.h"
#include "common/pose.h"
#include "io/geo.h"

namespace umf::exporter {

/// Writes `<stem>.txt` (TUM) and `<stem>.csv`.
Expected<void> exportTrajectory(const Trajectory& poses_enu, const io::EnuFrame& frame,
                                const std::string& stem);

}  // namespace umf::exporter
