#pragma once
// Overlap QA per session pair: where two sessions saw the same ground, how far apart are
// their surfaces? Two independent measures:
// - plane-to-plane separation: 3D voxels in which both sessions' points are planar (smallest
//   PCA eigenvalue small) with agreeing normals; the separation is the distance between the
//   two centroids along the mean normal;
// - a height-difference raster: each session's DSM (per cell, the mean height of the points in
//   the top band below the cell's highest point, robust to a single noisy return), A − B
//   where both have a value; cells over the tolerance grouped into connected regions and
//   listed (OpenCV connected components).
// Plain point clouds in, plain tables and rasters out; the GUI colours and shows them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/point_cloud.h"

namespace umf::eval {

struct OverlapConfig {
  double cell_m = 1.0;           ///< DSM cell
  double top_band_m = 0.3;       ///< DSM: points within this of the cell's highest point
  int min_points_cell = 2;       ///< DSM cells with fewer points stay empty
  double plane_voxel_m = 2.0;    ///< voxel of the plane-to-plane comparison
  int min_points_plane = 10;     ///< per session and voxel
  double planarity_m = 0.08;     ///< sqrt(λ3) below which a voxel's points form a plane
  double normal_agree_deg = 10;  ///< the two planes' normals must agree this well
  double tolerance_m = 0.10;     ///< |dz| over this is flagged
  int min_region_cells = 4;      ///< smaller flagged blobs are noise, not listed
};

/// A DSM difference A − B on a regular grid; NaN where the two do not overlap.
struct DifferenceRaster {
  int width = 0, height = 0;
  double x0 = 0.0, y0 = 0.0, cell_m = 1.0;  ///< cell (0, 0) has its lower-left corner at x0, y0
  std::vector<float> dz;                    ///< row-major, row 0 at y0
  float at(int col, int row) const { return dz[size_t(row) * size_t(width) + size_t(col)]; }
  /// The difference under a map position, NaN outside or where there is no overlap.
  float sample(double x, double y) const;
};

struct FlaggedRegion {
  double area_m2 = 0.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< map frame, metres
  double mean_dz_m = 0.0, max_abs_dz_m = 0.0;
};

struct PairOverlap {
  int session_a = 0, session_b = 0;         ///< indices into the given clouds
  double overlap_area_m2 = 0.0;             ///< DSM cells both sessions cover
  double area_a_m2 = 0.0, area_b_m2 = 0.0;  ///< DSM cells each session covers
  size_t plane_pairs = 0;                   ///< voxels compared plane to plane
  double separation_mean_m = 0.0, separation_p95_m = 0.0;
  double dz_mean_m = 0.0, dz_abs_p95_m = 0.0;
  DifferenceRaster raster;
  std::vector<FlaggedRegion> flagged;  ///< largest first
};

/// Every pair of the given per-session clouds (same frame) that overlaps at all.
std::vector<PairOverlap> overlapQa(const std::vector<PointCloud>& sessions,
                                   const OverlapConfig& config = {});

/// RGB888 rows (row 0 at the top, i.e. the raster's last row) of the raster in a blue-white-
/// red diverging colour map over ±range_m; dark grey where there is no overlap.
std::vector<uint8_t> colourizeDifference(const DifferenceRaster& raster, double range_m);

/// The QA table as CSV, one row per pair, with the session names given.
std::string overlapCsv(const std::vector<PairOverlap>& pairs,
                       const std::vector<std::string>& session_names);

}  // namespace umf::eval
