#include "eval/gp_coverage.h"

#include <cmath>

namespace umf::eval {

GpCoverage gpCoverage(const std::vector<rtk::GpPrediction>& predictions, const Trajectory& truth) {
  GpCoverage out;
  size_t inside = 0, axes = 0;
  double variance_gap = 0.0, variance_outside = 0.0;
  for (size_t i = 0; i < predictions.size() && i < truth.size(); ++i) {
    const auto& p = predictions[i];
    if (!p.valid) continue;
    const Eigen::Vector3d z =
        (truth[i].T_world_body.translation() - p.mean).cwiseQuotient(p.variance.cwiseSqrt());
    const std::string kind = p.in_gap                         ? "dropout"
                             : p.fix == io::FixType::RtkFixed ? "fixed"
                                                              : "float_or_single";
    auto& count = out.by_kind[kind];
    for (int a = 0; a < 3; ++a) {
      const bool in_band = std::abs(z[a]) <= 2.0;
      inside += in_band, ++axes;
      count.inside += in_band, ++count.axes;
    }
    const double horizontal = p.variance.head<2>().mean();
    if (p.in_gap)
      variance_gap += horizontal, ++out.in_gap;
    else
      variance_outside += horizontal, ++out.outside_gap;
  }
  out.coverage_2sigma = axes ? double(inside) / double(axes) : NAN;
  out.mean_h_variance_gap_m2 = out.in_gap ? variance_gap / double(out.in_gap) : NAN;
  out.mean_h_variance_outside_m2 =
      out.outside_gap ? variance_outside / double(out.outside_gap) : NAN;
  return out;
}

}  // namespace umf::eval
