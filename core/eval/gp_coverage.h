#pragma once
// How well the MOGP-RTK's uncertainty describes the truth: the share of true positions inside
// the GP's ±2σ band (per axis; ≈ 95 % when the band is honest), per kind of epoch, and the
// band's mean horizontal variance inside and outside RTK dropouts.
#include <map>
#include <string>
#include <vector>

#include "common/pose.h"
#include "rtk/local_gp.h"

namespace umf::eval {

struct GpCoverage {
  struct Count {
    size_t inside = 0, axes = 0;  ///< axis samples inside the ±2σ band, and all of them
  };
  double coverage_2sigma = 0.0;
  /// "fixed", "float_or_single", "dropout" (the prediction's nearest sample or its gap).
  std::map<std::string, Count> by_kind;
  size_t in_gap = 0, outside_gap = 0;  ///< predictions
  double mean_h_variance_gap_m2 = 0.0, mean_h_variance_outside_m2 = 0.0;
};

/// `truth` holds the true body positions at the predictions' scans, in the predictions'
/// frame, one per prediction (same order); invalid predictions are skipped.
GpCoverage gpCoverage(const std::vector<rtk::GpPrediction>& predictions, const Trajectory& truth);

}  // namespace umf::eval
