#include "rtk/local_gp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace umf::rtk {
namespace {

struct WindowData {
  Eigen::VectorXd t;      // centred times
  Eigen::MatrixXd y;      // n × 3 positions
  Eigen::MatrixXd noise;  // n × 3 reported variances σ²
  double t_centre = 0.0;
};

WindowData prepare(const std::vector<GpSample>& window) {
  WindowData d;
  const Eigen::Index n = Eigen::Index(window.size());
  d.t.resize(n), d.y.resize(n, 3), d.noise.resize(n, 3);
  for (const auto& s : window) d.t_centre += s.t_s / double(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& s = window[size_t(i)];
    d.t[i] = s.t_s - d.t_centre;  // centred: raw GNSS seconds (~1e9) would ruin the kernel
    d.y.row(i) = s.position.transpose();
    d.noise.row(i) << s.sigma_h_m * s.sigma_h_m, s.sigma_h_m * s.sigma_h_m,
        s.sigma_v_m * s.sigma_v_m;
  }
  return d;
}

Eigen::MatrixXd rbf(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const GpHyper& h) {
  Eigen::MatrixXd k(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i)
    for (Eigen::Index j = 0; j < b.size(); ++j) {
      const double d = a[i] - b[j];
      k(i, j) = h.sigma_f_m * h.sigma_f_m * std::exp(-0.5 * d * d / (h.length_s * h.length_s));
    }
  return k;
}

// Residual of the ordinary least-squares line through (t, y).
Eigen::VectorXd detrend(const Eigen::VectorXd& t, const Eigen::VectorXd& y) {
  Eigen::MatrixXd H(t.size(), 2);
  H.col(0).setOnes();
  H.col(1) = t;
  const Eigen::Vector2d beta = (H.transpose() * H).ldlt().solve(H.transpose() * y);
  return y - H * beta;
}

Eigen::Vector3d clampLog(const Eigen::Vector3d& x, const GpConfig& c) {
  return {std::clamp(x[0], std::log(c.length_min_s), std::log(c.length_max_s)),
          std::clamp(x[1], std::log(c.sigma_f_min_m), std::log(c.sigma_f_max_m)),
          std::clamp(x[2], std::log(c.lambda_min), std::log(c.lambda_max))};
}

GpHyper fromLog(const Eigen::Vector3d& x) {
  return {std::exp(x[0]), std::exp(x[1]), std::exp(x[2])};
}
Eigen::Vector3d toLog(const GpHyper& h) {
  return {std::log(h.length_s), std::log(h.sigma_f_m), std::log(h.lambda)};
}

}  // namespace

std::vector<size_t> localWindow(const std::vector<GpSample>& samples, double t, int n) {
  const size_t total = samples.size();
  const size_t split =
      size_t(std::lower_bound(samples.begin(), samples.end(), t,
                              [](const GpSample& s, double v) { return s.t_s < v; }) -
             samples.begin());
  size_t before = std::min<size_t>(size_t(n), split),
         after = std::min<size_t>(size_t(n), total - split);
  // Near an end, top up from the other side so the window keeps 2n samples when it can.
  if (before < size_t(n)) after = std::min(total - split, after + (size_t(n) - before));
  if (after < size_t(n)) before = std::min(split, before + (size_t(n) - after));
  std::vector<size_t> indices;
  for (size_t i = split - before; i < split + after; ++i) indices.push_back(i);
  return indices;
}

double windowLogLikelihood(const std::vector<GpSample>& window, const GpHyper& hyper,
                           Eigen::Vector3d* gradient) {
  const WindowData d = prepare(window);
  const Eigen::Index n = d.t.size();
  const Eigen::MatrixXd K = rbf(d.t, d.t, hyper);
  Eigen::MatrixXd D2(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) D2(i, j) = (d.t[i] - d.t[j]) * (d.t[i] - d.t[j]);
  const double l2 = hyper.length_s * hyper.length_s, lambda2 = hyper.lambda * hyper.lambda;
  const Eigen::MatrixXd dK_dlogl = K.cwiseProduct(D2) / l2;
  double total = 0.0;
  if (gradient) gradient->setZero();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::VectorXd noise = lambda2 * d.noise.col(axis);
    const Eigen::MatrixXd Ky = K + Eigen::MatrixXd(noise.asDiagonal());
    const Eigen::LLT<Eigen::MatrixXd> llt(Ky);
    if (llt.info() != Eigen::Success) return -1e300;
    const Eigen::VectorXd r = detrend(d.t, d.y.col(axis));
    const Eigen::VectorXd alpha = llt.solve(r);
    const Eigen::MatrixXd L = llt.matrixL();
    total += -0.5 * r.dot(alpha) - L.diagonal().array().log().sum() -
             0.5 * double(n) * std::log(2 * M_PI);
    if (gradient) {
      // ∂L/∂θ = ½ tr((ααᵀ − Ky⁻¹) ∂Ky/∂θ)
      const Eigen::MatrixXd W =
          alpha * alpha.transpose() - llt.solve(Eigen::MatrixXd::Identity(n, n));
      (*gradient)[0] += 0.5 * W.cwiseProduct(dK_dlogl).sum();
      (*gradient)[1] += 0.5 * W.cwiseProduct(2.0 * K).sum();
      (*gradient)[2] += 0.5 * (W.diagonal().array() * 2.0 * noise.array()).sum();
    }
  }
  return total;
}

std::vector<std::vector<GpSample>> fittingWindows(const std::vector<GpSample>& samples,
                                                  const GpConfig& config) {
  std::vector<std::vector<GpSample>> windows;
  if (samples.size() < 5) return windows;
  const int count = std::max(1, std::min<int>(config.fit_windows, int(samples.size()) / 4));
  for (int k = 0; k < count; ++k) {
    const size_t centre = size_t((k + 0.5) * double(samples.size()) / count);
    std::vector<GpSample> window;
    for (size_t i : localWindow(samples, samples[centre].t_s, config.neighbours_each_side))
      window.push_back(samples[i]);
    windows.push_back(std::move(window));
  }
  return windows;
}

double totalLogLikelihood(const std::vector<std::vector<GpSample>>& windows, const GpHyper& hyper) {
  double total = 0.0;
  for (const auto& w : windows) total += windowLogLikelihood(w, hyper);
  return total;
}

GpFit fitHyperParameters(const std::vector<GpSample>& samples, const GpConfig& config) {
  GpFit fit;
  const auto windows = fittingWindows(samples, config);
  if (windows.empty()) return fit;
  auto objective = [&](const Eigen::Vector3d& x, Eigen::Vector3d* g) {
    double total = 0.0;
    if (g) g->setZero();
    for (const auto& w : windows) {
      Eigen::Vector3d gw;
      total += windowLogLikelihood(w, fromLog(x), g ? &gw : nullptr);
      if (g) *g += gw;
    }
    return total;
  };
  // Start from the best point of a coarse log-grid, then projected gradient ascent with
  // backtracking on the log-parameters.
  const Eigen::Vector3d lo = clampLog(Eigen::Vector3d::Constant(-1e9), config);
  const Eigen::Vector3d hi = clampLog(Eigen::Vector3d::Constant(1e9), config);
  Eigen::Vector3d x = toLog(GpHyper{});
  double best = -1e300;
  constexpr int kGrid = 6;
  for (int a = 0; a < kGrid; ++a)
    for (int b = 0; b < kGrid; ++b)
      for (int c = 0; c < kGrid; ++c) {
        const Eigen::Vector3d candidate =
            lo + (hi - lo).cwiseProduct(Eigen::Vector3d(a, b, c) / (kGrid - 1));
        const double value = objective(candidate, nullptr);
        if (value > best) best = value, x = candidate;
      }
  double step = 0.5;
  for (fit.iterations = 0; fit.iterations < 200; ++fit.iterations) {
    Eigen::Vector3d g;
    const double value = objective(x, &g);
    if (g.norm() < 1e-8) break;
    bool improved = false;
    for (int tries = 0; tries < 30; ++tries) {
      const Eigen::Vector3d candidate = clampLog(x + step * g.normalized(), config);
      const double cv = objective(candidate, nullptr);
      if (cv > value + 1e-9) {
        x = candidate, best = cv, improved = true;
        step = std::min(step * 2.0, 2.0);
        break;
      }
      step *= 0.5;
    }
    if (!improved || step < 1e-7) break;
  }
  fit.hyper = fromLog(x);
  fit.log_likelihood = objective(x, nullptr);
  return fit;
}

GpPrediction predictFromWindow(const std::vector<GpSample>& window, const GpHyper& hyper,
                               double t) {
  GpPrediction out;
  out.t_s = t;
  if (window.size() < 3) return out;
  const WindowData d = prepare(window);
  const Eigen::Index n = d.t.size();
  const double ts = t - d.t_centre;
  const Eigen::MatrixXd K = rbf(d.t, d.t, hyper);
  const Eigen::VectorXd k_star = rbf(d.t, Eigen::VectorXd::Constant(1, ts), hyper).col(0);
  Eigen::MatrixXd H(2, n);  // linear-trend basis h(t) = [1, t]
  H.row(0).setOnes();
  H.row(1) = d.t.transpose();
  const Eigen::Vector2d h_star(1.0, ts);
  const double lambda2 = hyper.lambda * hyper.lambda;
  double nearest = 1e300;
  for (const auto& s : window) nearest = std::min(nearest, std::abs(s.t_s - t));
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::MatrixXd Ky = K + Eigen::MatrixXd((lambda2 * d.noise.col(axis)).asDiagonal());
    const Eigen::LLT<Eigen::MatrixXd> llt(Ky);
    const Eigen::VectorXd y = d.y.col(axis);
    const Eigen::MatrixXd Kinv_Ht = llt.solve(H.transpose());  // n × 2
    const Eigen::Matrix2d A = H * Kinv_Ht;                     // H Ky⁻¹ Hᵀ
    const Eigen::Vector2d beta = A.ldlt().solve(Kinv_Ht.transpose() * y);
    const Eigen::VectorXd Kinv_k = llt.solve(k_star);
    const Eigen::VectorXd residual = y - H.transpose() * beta;
    out.mean[axis] = Kinv_k.dot(residual) + h_star.dot(beta);
    const Eigen::Vector2d R = h_star - H * Kinv_k;
    const double prior = hyper.sigma_f_m * hyper.sigma_f_m;
    out.latent_variance[axis] =
        std::max(0.0, prior - k_star.dot(Kinv_k) + R.dot(A.ldlt().solve(R)));
  }
  // The nearest sample's own measurement variance (see GpPrediction::variance).
  const GpSample* closest = &window.front();
  for (const auto& s : window)
    if (std::abs(s.t_s - t) < std::abs(closest->t_s - t)) closest = &s;
  const Eigen::Vector3d measurement(closest->sigma_h_m * closest->sigma_h_m,
                                    closest->sigma_h_m * closest->sigma_h_m,
                                    closest->sigma_v_m * closest->sigma_v_m);
  out.variance = out.latent_variance + lambda2 * measurement;
  out.fix = closest->fix;
  out.in_gap = nearest > 0;  // refined by predict() with the configured tolerance
  out.valid = true;
  return out;
}

std::vector<GpPrediction> predict(const std::vector<GpSample>& samples, const GpHyper& hyper,
                                  const std::vector<double>& queries, const GpConfig& config) {
  std::vector<GpPrediction> out;
  out.reserve(queries.size());
  std::vector<size_t> last_indices;
  std::vector<GpSample> window;
  for (double t : queries) {
    const auto indices = localWindow(samples, t, config.neighbours_each_side);
    if (indices != last_indices) {
      window.clear();
      for (size_t i : indices) window.push_back(samples[i]);
      last_indices = indices;
    }
    GpPrediction p = predictFromWindow(window, hyper, t);
    double nearest = 1e300;
    for (const auto& s : window) nearest = std::min(nearest, std::abs(s.t_s - t));
    p.in_gap = nearest > config.max_gap_s;
    out.push_back(p);
  }
  return out;
}

}  // namespace umf::rtk
