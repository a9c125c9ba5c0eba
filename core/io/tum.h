#pragma once
// TUM trajectory files: `t tx ty tz qx qy qz qw` per line, `#` comments (FAST-LIVO2, evo).
#include <string>

#include "common/error.h"
#include "common/pose.h"

namespace umf::io {

/// Reads a TUM file. Rejects non-numeric fields, NaN / Inf, quaternions whose norm is off by
/// more than `quaternion_tolerance`, and timestamps that do not strictly increase.
Expected<Trajectory> readTum(const std::string& path, double quaternion_tolerance = 1e-3);

/// Writes `trajectory` with 6-decimal timestamps and 9 significant digits elsewhere.
Expected<void> writeTum(const std::string& path, const Trajectory& trajectory);

}  // namespace umf::io
