#pragma once
// PCD scans through PCL (ascii, binary, binary_compressed). The PCL types stay in pcd.cpp.
#include <string>

#include "common/error.h"
#include "common/point_cloud.h"

namespace umf::io {

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

/// Reads x y z and, when present, intensity and packed rgb / rgba. Checks the header before
/// PCL parses the data, so that a bad header or truncated data gets a precise message; points
/// with non-finite coordinates are an error (`allow_nonfinite` drops them instead).
Expected<PointCloud> readPcd(const std::string& path, bool allow_nonfinite = false);

/// Writes x y z intensity (and rgb when present).
Expected<void> writePcd(const std::string& path, const PointCloud& cloud,
                        PcdEncoding encoding = PcdEncoding::Binary);

}  // namespace umf::io
