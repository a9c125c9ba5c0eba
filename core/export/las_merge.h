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

/// A LAS 1.4 file's header and VLRs (everything before the point records), checked against its
/// size on disk; what a merge or a tile set copies records under.
struct LasHead {
  std::string path;
  std::string head;
  uint64_t count = 0;
  uint32_t point_offset = 0;
  uint16_t record_length = 0;
  uint8_t format = 0;
  double scale[3] = {1, 1, 1}, offset[3] = {0, 0, 0};
};

Expected<LasHead> readLasHead(const std::string& path);
/// Same point format, record length, scale, offset and VLRs byte for byte.
bool sameLasLayout(const LasHead& a, const LasHead& b);
/// The heads of `inputs`, all of the first one's layout; an input that cannot be read or
/// differs is an error naming it.
Expected<std::vector<LasHead>> readLasHeads(const std::vector<std::string>& inputs);

/// Point counts by return number and bounds (max x, min x, max y, min y, max z, min z) of a
/// set of records, summed as they are added.
struct LasTally {
  uint64_t count = 0;
  uint64_t by_return[15] = {};
  double bounds[6];
  LasTally();
  void add(const LasTally& other);
};

/// `like`'s header and VLRs with the counts and bounds of `tally`.
std::string lasHeadFor(const LasHead& like, const LasTally& tally);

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
