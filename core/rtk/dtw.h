#pragma once
// Dynamic time warping of two scalar sequences, cost |a_i − b_j|, monotone and continuous
// path from (0, 0) to (m−1, n−1), inside a Sakoe–Chiba band around the (rescaled) diagonal.
// Memory is O(m · band): only the band's costs and back-pointers are kept.
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace umf::rtk {

struct DtwConfig {
  int band = -1;           ///< band half-width in samples of the longer sequence; < 0: auto
  int display_size = 160;  ///< side of the downsampled cost matrix kept for plots
  bool operator==(const DtwConfig&) const = default;
};

struct DtwResult {
  std::vector<std::pair<int, int>> path;  ///< (i in a, j in b), from (0,0) to (m−1,n−1)
  double total_cost = 0.0;
  int band = 0;
  Eigen::MatrixXf display_cost;  ///< |a_i − b_j| on a display-sized grid
};

DtwResult dtw(const std::vector<double>& a, const std::vector<double>& b,
              const DtwConfig& config = {});

}  // namespace umf::rtk
