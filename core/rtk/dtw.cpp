#include "rtk/dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace umf::rtk {

DtwResult dtw(const std::vector<double>& a, const std::vector<double>& b, const DtwConfig& config) {
  DtwResult result;
  const int m = int(a.size()), n = int(b.size());
  if (m == 0 || n == 0) return result;
  // Band in b-indices around j ≈ i·(n−1)/(m−1); wide enough to reach both corners.
  const int automatic = std::max(10, int(0.15 * std::max(m, n)));
  const int band = std::max(config.band >= 0 ? config.band : automatic, 1 + std::abs(m - n) / 2);
  result.band = band;
  auto centre = [&](int i) { return m == 1 ? 0 : int(std::lround(double(i) * (n - 1) / (m - 1))); };
  std::vector<int> lo(static_cast<size_t>(m)), hi(static_cast<size_t>(m));
  for (int i = 0; i < m; ++i) {
    lo[size_t(i)] = std::max(0, centre(i) - band);
    hi[size_t(i)] = std::min(n - 1, centre(i) + band);
  }
  // Rows must overlap for continuity: widen where the rescaled diagonal jumps.
  for (int i = 1; i < m; ++i) lo[size_t(i)] = std::min(lo[size_t(i)], hi[size_t(i - 1)]);
  lo[0] = 0, hi[size_t(m - 1)] = n - 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> cost(static_cast<size_t>(m));
  std::vector<std::vector<uint8_t>> from(
      static_cast<size_t>(m));  // 0 diagonal, 1 up (i−1), 2 left (j−1)
  auto at = [&](int i, int j) -> double {
    if (i < 0 || j < lo[size_t(i)] || j > hi[size_t(i)]) return kInf;
    return cost[size_t(i)][size_t(j - lo[size_t(i)])];
  };
  for (int i = 0; i < m; ++i) {
    cost[size_t(i)].assign(size_t(hi[size_t(i)] - lo[size_t(i)] + 1), kInf);
    from[size_t(i)].assign(cost[size_t(i)].size(), 0);
    for (int j = lo[size_t(i)]; j <= hi[size_t(i)]; ++j) {
      const double local = std::abs(a[size_t(i)] - b[size_t(j)]);
      double best;
      uint8_t dir = 0;
      if (i == 0 && j == 0) {
        best = 0.0;
      } else {
        const double diag = at(i - 1, j - 1), up = at(i - 1, j),
                     left = j > lo[size_t(i)] ? at(i, j - 1) : kInf;
        best = diag, dir = 0;
        if (up < best) best = up, dir = 1;
        if (left < best) best = left, dir = 2;
      }
      cost[size_t(i)][size_t(j - lo[size_t(i)])] = best + local;
      from[size_t(i)][size_t(j - lo[size_t(i)])] = dir;
    }
  }
  result.total_cost = at(m - 1, n - 1);
  for (int i = m - 1, j = n - 1;;) {
    result.path.emplace_back(i, j);
    if (i == 0 && j == 0) break;
    const uint8_t dir = from[size_t(i)][size_t(j - lo[size_t(i)])];
    if (dir == 0)
      --i, --j;
    else if (dir == 1)
      --i;
    else
      --j;
  }
  std::reverse(result.path.begin(), result.path.end());
  const int rows = std::min(m, config.display_size), cols = std::min(n, config.display_size);
  result.display_cost.resize(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      result.display_cost(r, c) = float(std::abs(a[size_t(r * (m - 1) / std::max(1, rows - 1))] -
                                                 b[size_t(c * (n - 1) / std::max(1, cols - 1))]));
  return result;
}

}  // namespace umf::rtk
