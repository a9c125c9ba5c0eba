#pragma once
// A map too large for one LAS file delivered as a tile set: the point records of several LAS
// 1.4 files (a cluster workflow's map parts) routed into square tiles of a fixed grid in the
// map's own coordinates (UTM or local ENU metres), one LAS 1.4 file per tile named by its
// lower-left corner, and an index (index.json) listing every tile's file, cell, bounds, point
// count and points per source (session). Records are copied as bytes; the header and VLRs
// (the CRS) are the first input's, with each tile's counts and bounds.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"

namespace umf::exporter {

struct LasTile {
  std::string file;        ///< in the tile set's folder
  int64_t ix = 0, iy = 0;  ///< cell: x in [ix, ix + 1) · cell_m
  double min[3] = {0, 0, 0}, max[3] = {0, 0, 0};
  uint64_t points = 0;
  std::map<uint16_t, uint64_t> points_per_source;
};

struct LasTileSet {
  double cell_m = 0.0;
  uint64_t points = 0;
  std::vector<LasTile> tiles;  ///< ordered by (iy, ix)
};

/// Routes the records of `inputs` (the layout rules of mergeLas) into tiles of `cell_m` in
/// `folder` (created; its tiles and index.json written atomically, nothing else touched).
Expected<LasTileSet> writeLasTileSet(const std::vector<std::string>& inputs,
                                     const std::string& folder, double cell_m);

/// The index a tile set's folder holds, checked (files named inside the folder, counts).
Expected<LasTileSet> readLasTileIndex(const std::string& folder);

}  // namespace umf::exporter
