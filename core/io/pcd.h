#pragma once
// PCD scans (ascii, binary, binary_compressed): read by our own validating decoder, written
// through PCL. The PCL types stay in pcd.cpp.
#include <string>

#include "common/error.h"
#include "common/point_cloud.h"

namespace umf::io {

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

/// Reads x y z and, when present, intensity and packed rgb / rgba. Every header value is checked
/// against the others and the file size before any allocation, so that a bad header, a short
/// ASCII line or truncated / corrupt compressed data gets a precise message (line or byte);
/// points with non-finite coordinates are an error (`allow_nonfinite` drops them instead).
Expected<PointCloud> readPcd(const std::string& path, bool allow_nonfinite = false);

/// Writes x y z intensity (and rgb when present).
Expected<void> writePcd(const std::string& path, const PointCloud& cloud,
                        PcdEncoding encoding = PcdEncoding::Binary);

}  // namespace umf::io
