#pragma once
// Local multi-output Gaussian process for RTK positions (the paper's MOGP-RTK).
//
// For a query time, the 10 nearest RTK samples before and the 10 after form a local window.
// Each axis a is a GP over time with an RBF kernel k(t,t') = σ_f² exp(−(t−t')²/(2ℓ²)) and
// heteroscedastic noise R_a = λ² diag(σ_{i,a}²) from the receiver-reported accuracy
// (σx = σy = σh, σz = σv). θ = {ℓ, σ_f, λ} is shared by x, y and z.
//
// Mean function: a local linear trend in time with a vague prior on its coefficients
// (Rasmussen & Williams 2006, §2.7). A UAV flies at nearly constant velocity, so the trend
// carries the motion and the RBF only the curvature; and, unlike a constant mean, the trend's
// own uncertainty enters the predictive variance, which therefore keeps growing with the
// distance to the samples inside a dropout instead of settling at σ_f²: never a confident
// extrapolation.
//
// Hyper-parameters maximise the log marginal likelihood summed over axes and over local
// windows spread along the session, on log-parameters within bounds, with analytic
// gradients (the residuals of each window's least-squares trend are the GP's data).
#include <Eigen/Core>
#include <vector>

#include "common/error.h"
#include "io/rtk.h"

namespace umf::rtk {

struct GpSample {
  double t_s = 0.0;          ///< on the clock the queries use
  Eigen::Vector3d position;  ///< metres
  double sigma_h_m = 0.02, sigma_v_m = 0.03;
  io::FixType fix = io::FixType::RtkFixed;
};

struct GpHyper {
  double length_s = 1.0;   ///< ℓ
  double sigma_f_m = 0.5;  ///< σ_f
  double lambda = 1.0;     ///< λ, scales the reported sigma
};

struct GpConfig {
  int neighbours_each_side = 10;
  double length_min_s = 0.05, length_max_s = 30.0;
  double sigma_f_min_m = 1e-3, sigma_f_max_m = 50.0;
  double lambda_min = 0.2, lambda_max = 10.0;
  int fit_windows = 60;    ///< local windows used to fit θ
  double max_gap_s = 0.5;  ///< a query farther than this from both neighbours is "in a gap"
  bool operator==(const GpConfig&) const = default;
};

struct GpPrediction {
  double t_s = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  /// Per axis, m²: the latent variance plus λ²σ² of the nearest sample. Receiver errors are
  /// correlated in time (multipath, float ambiguities) and do not average out over a window,
  /// so the RTK factor's covariance keeps the measurement's own variance.
  Eigen::Vector3d variance = Eigen::Vector3d::Zero();
  Eigen::Vector3d latent_variance = Eigen::Vector3d::Zero();  ///< the GP's alone, m²
  io::FixType fix = io::FixType::RtkFixed;  ///< the nearest sample's solution type
  bool in_gap = false;                      ///< farther than max_gap_s from the nearest sample
  bool valid = false;                       ///< false when there are fewer than 3 samples in all
};

/// Indices of the local window of `t`: up to n samples before and n after (topped up from
/// the other side near the ends). `samples` must be time-ordered.
std::vector<size_t> localWindow(const std::vector<GpSample>& samples, double t, int n);

/// Log marginal likelihood summed over the three axes of one window, and its gradient with
/// respect to (log ℓ, log σ_f, log λ).
double windowLogLikelihood(const std::vector<GpSample>& window, const GpHyper& hyper,
                           Eigen::Vector3d* gradient = nullptr);

struct GpFit {
  GpHyper hyper;
  double log_likelihood = 0.0;  ///< summed over the fitting windows
  int iterations = 0;
};

GpFit fitHyperParameters(const std::vector<GpSample>& samples, const GpConfig& config = {});
/// The windows fitHyperParameters uses (for tests and diagnostics).
std::vector<std::vector<GpSample>> fittingWindows(const std::vector<GpSample>& samples,
                                                  const GpConfig& config);
double totalLogLikelihood(const std::vector<std::vector<GpSample>>& windows, const GpHyper& hyper);

/// Prediction at `t` from the given window (the GP with a linear-trend mean).
GpPrediction predictFromWindow(const std::vector<GpSample>& window, const GpHyper& hyper, double t);
/// Predictions at every query time (ascending), each from its own local window.
std::vector<GpPrediction> predict(const std::vector<GpSample>& samples, const GpHyper& hyper,
                                  const std::vector<double>& queries, const GpConfig& config = {});

}  // namespace umf::rtk
