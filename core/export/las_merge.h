#pragma once
// One LAS 1.4 file from several written by LasWriter with the same layout (the map tiles of a
// cluster workflow): the header and VLRs of the first, the point records of all in order,
// counts and bounds summed up. The records are copied as bytes, so the merge streams at disk
// speed and holds one block in memory.
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"

namespace umf::exporter {

struct LasMergeResult {
  uint64_t points = 0;
  std::vector<uint64_t> points_per_input;
};

/// Merges `inputs` into `output` (written atomically). Every input must be LAS 1.4 with the
/// same point format, record length, scale, offset and VLRs; an input that differs, is
/// truncated or holds extended VLRs is an error naming it.
Expected<LasMergeResult> mergeLas(const std::vector<std::string>& inputs,
                                  const std::string& output);

}  // namespace umf::exporter
