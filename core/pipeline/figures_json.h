#pragma once
// The data behind the accuracy report's figures, written beside report.json as figures.json
// (report.json stays a readable summary): per session the MOGP-RTK prediction at the scan
// times (σ per axis, the final map's distance from the RTK mean, the fix type, gaps), and per
// overlapping session pair the height-difference raster, both thinned to a figure's
// resolution.
#include <string>
#include <vector>

#include "eval/overlap_qa.h"
#include "io/session.h"
#include "pipeline/run.h"

namespace umf::pipeline {

struct FigureLimits {
  size_t rtk_samples = 400;  ///< per session, at most (every k-th scan)
  int raster_cells = 120;    ///< cells on a raster's longer side, at most (block means)
};

/// figures.json's text for a run (`overlap`: the pairs the report's overlap table lists).
std::string reportFiguresJson(const std::vector<io::Session>& sessions, const RunResult& result,
                              const std::vector<eval::PairOverlap>& overlap,
                              const FigureLimits& limits = {});

/// `raster` with cells merged in blocks of `factor` × `factor` (the mean of the finite cells,
/// NaN where a block has none).
eval::DifferenceRaster thinRaster(const eval::DifferenceRaster& raster, int factor);

}  // namespace umf::pipeline
