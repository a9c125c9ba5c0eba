#include <Eigen/LU>
#include <QtTest>
#include <random>

#include "rtk/local_gp.h"

using namespace umf::rtk;

namespace {

// 5 Hz samples of a turning trajectory with fixed-RTK noise and a 6 s dropout at t = 40 s.
std::vector<GpSample> samples(uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::vector<GpSample> out;
  for (double t = 0; t < 80; t += 0.2) {
    if (t > 40 && t < 46) continue;
    const Eigen::Vector3d p(30 * std::cos(t / 10), 30 * std::sin(t / 10), 100 + 0.3 * std::sin(t));
    out.push_back(
        {1.7e9 + t, p + Eigen::Vector3d(0.02 * n(rng), 0.02 * n(rng), 0.03 * n(rng)), 0.02, 0.03});
  }
  return out;
}

// The same prediction written out with explicit inverses (independent of the LLT path).
void densePrediction(const std::vector<GpSample>& w, const GpHyper& h, double t,
                     Eigen::Vector3d& mean, Eigen::Vector3d& var) {
  const int n = int(w.size());
  double centre = 0;
  for (const auto& s : w) centre += s.t_s / n;
  Eigen::VectorXd tt(n);
  for (int i = 0; i < n; ++i) tt[i] = w[size_t(i)].t_s - centre;
  const double ts = t - centre;
  auto k = [&](double a, double b) {
    return h.sigma_f_m * h.sigma_f_m *
           std::exp(-0.5 * (a - b) * (a - b) / (h.length_s * h.length_s));
  };
  Eigen::MatrixXd K(n, n), H(2, n);
  Eigen::VectorXd ks(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) K(i, j) = k(tt[i], tt[j]);
    ks[i] = k(tt[i], ts);
    H(0, i) = 1, H(1, i) = tt[i];
  }
  for (int a = 0; a < 3; ++a) {
    Eigen::MatrixXd Ky = K;
    Eigen::VectorXd y(n);
    for (int i = 0; i < n; ++i) {
      const double s = a < 2 ? w[size_t(i)].sigma_h_m : w[size_t(i)].sigma_v_m;
      Ky(i, i) += h.lambda * h.lambda * s * s;
      y[i] = w[size_t(i)].position[a];
    }
    const Eigen::MatrixXd Kinv = Ky.fullPivLu().inverse();
    const Eigen::Matrix2d A = H * Kinv * H.transpose();
    const Eigen::Vector2d beta = A.inverse() * H * Kinv * y;
    const Eigen::Vector2d hs(1, ts);
    mean[a] = ks.dot(Kinv * (y - H.transpose() * beta)) + hs.dot(beta);
    const Eigen::Vector2d R = hs - H * Kinv * ks;
    var[a] = k(ts, ts) - ks.dot(Kinv * ks) + R.dot(A.inverse() * R);
  }
}

}  // namespace

class TestLocalGp : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void predictionMatchesADenseComputation() {
    const auto data = samples(1);
    const GpHyper hyper{0.8, 0.4, 1.2};
    for (double t : {1.7e9 + 10.05, 1.7e9 + 42.0, 1.7e9 + 0.01, 1.7e9 + 79.9}) {
      std::vector<GpSample> window;
      for (size_t i : localWindow(data, t, 10)) window.push_back(data[i]);
      QCOMPARE(window.size(), size_t(20));
      const auto p = predictFromWindow(window, hyper, t);
      Eigen::Vector3d mean, var;
      densePrediction(window, hyper, t, mean, var);
      QVERIFY2((p.mean - mean).cwiseAbs().maxCoeff() < 1e-9,
               qPrintable(QString::number((p.mean - mean).norm())));
      QVERIFY2((p.latent_variance - var).cwiseAbs().maxCoeff() < 1e-9,
               qPrintable(QString::number((p.latent_variance - var).norm())));
    }
  }

  void gradientMatchesFiniteDifferences() {
    const auto data = samples(2);
    std::vector<GpSample> window(data.begin() + 50, data.begin() + 70);
    const GpHyper h{0.9, 0.3, 1.1};
    Eigen::Vector3d g;
    windowLogLikelihood(window, h, &g);
    const double e = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d x(std::log(h.length_s), std::log(h.sigma_f_m), std::log(h.lambda)), y = x;
      x[k] += e, y[k] -= e;
      auto at = [&](const Eigen::Vector3d& v) {
        return windowLogLikelihood(window, {std::exp(v[0]), std::exp(v[1]), std::exp(v[2])});
      };
      const double numeric = (at(x) - at(y)) / (2 * e);
      QVERIFY2(std::abs(numeric - g[k]) < 1e-4 * std::max(1.0, std::abs(numeric)),
               qPrintable(QStringLiteral("%1 vs %2").arg(numeric).arg(g[k])));
    }
  }

  void fittedLikelihoodIsNotBelowAGridSearch() {
    const auto data = samples(3);
    GpConfig config;
    const auto fit = fitHyperParameters(data, config);
    const auto windows = fittingWindows(data, config);
    double grid_best = -1e300;
    for (int a = 0; a < 15; ++a)
      for (int b = 0; b < 15; ++b)
        for (int c = 0; c < 15; ++c) {
          const GpHyper h{
              std::exp(std::log(config.length_min_s) +
                       a / 14.0 * std::log(config.length_max_s / config.length_min_s)),
              std::exp(std::log(config.sigma_f_min_m) +
                       b / 14.0 * std::log(config.sigma_f_max_m / config.sigma_f_min_m)),
              std::exp(std::log(config.lambda_min) +
                       c / 14.0 * std::log(config.lambda_max / config.lambda_min))};
          grid_best = std::max(grid_best, totalLogLikelihood(windows, h));
        }
    QVERIFY2(fit.log_likelihood >= grid_best - 1e-9,
             qPrintable(QStringLiteral("fit %1 < grid %2").arg(fit.log_likelihood).arg(grid_best)));
    QVERIFY(fit.hyper.lambda > 0.5 && fit.hyper.lambda < 2.0);  // reported sigma is honest here
  }

  void dropoutsGetLargerVarianceAndTheBandCoversTheTruth() {
    const auto data = samples(4);
    const auto fit = fitHyperParameters(data);
    std::vector<double> queries;
    for (double t = 1; t < 79; t += 0.1) queries.push_back(1.7e9 + t);
    const auto predictions = predict(data, fit.hyper, queries);
    double gap = 0, outside = 0;
    int n_gap = 0, n_out = 0, inside = 0;
    for (const auto& p : predictions) {
      const double t = p.t_s - 1.7e9;
      const Eigen::Vector3d truth(30 * std::cos(t / 10), 30 * std::sin(t / 10),
                                  100 + 0.3 * std::sin(t));
      for (int a = 0; a < 3; ++a)
        inside += std::abs(truth[a] - p.mean[a]) <= 2 * std::sqrt(p.variance[a]);
      (p.in_gap ? gap : outside) += p.variance.x();
      (p.in_gap ? n_gap : n_out)++;
    }
    QVERIFY(n_gap > 40);
    QVERIFY2(gap / n_gap > 20 * outside / n_out,
             qPrintable(QStringLiteral("%1 vs %2").arg(gap / n_gap).arg(outside / n_out)));
    const double coverage = double(inside) / (3.0 * predictions.size());
    QVERIFY2(coverage > 0.9, qPrintable(QString::number(coverage)));
  }

  void windowTopsUpNearTheEnds() {
    const auto data = samples(5);
    const auto w = localWindow(data, data.front().t_s - 5, 10);
    QCOMPARE(w.size(), size_t(20));
    QCOMPARE(w.front(), size_t(0));
  }
};

QTEST_APPLESS_MAIN(TestLocalGp)
#include "test_local_gp.moc"
