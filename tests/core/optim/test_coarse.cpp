// The coarse pose graph on a hand-made track: odometry with a known drift, RTK with a float
// episode whose error wanders, and the correlation weighting of the RTK factors.
#include <QtTest>
#include <random>

#include "optim/pose_graph.h"

using namespace umf;

namespace {

constexpr double kRate = 10.0;                      // scans a second
constexpr double kSpeed = 8.0;                      // m/s, straight along east
constexpr size_t kScans = 1200;                     // two minutes
constexpr double kOdometryScale = 1.003;            // LIO-like: 0.3 % too long
constexpr size_t kFloatFrom = 500, kFloatTo = 700;  // a 20 s float episode
const Eigen::Vector3d kFloatBias(0.6, -0.4, 0.5);   // what the float solution wanders to

Eigen::Vector3d truePosition(size_t i) {
  return {kSpeed * double(i) / kRate, 0.0, 50.0};
}

struct Scenario {
  Trajectory odometry;
  optim::Problem problem;
};

// Odometry that drifts 0.3 % in scale; RTK fixed at 2 cm except a float episode that sits on a
// smooth bias of up to 0.9 m while it reports 0.25 m (as receivers do).
Scenario makeScenario() {
  Scenario s;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (size_t i = 0; i < kScans; ++i) {
    StampedPose p;
    p.t_s = double(i) / kRate;
    p.T_world_body.translation() = kOdometryScale * truePosition(i);
    s.odometry.push_back(p);
  }
  optim::Track track;
  track.odometry = &s.odometry;
  for (size_t i = 0; i < kScans; i += 20) {
    track.keyframe_scans.push_back(i);
    track.keyframes.push_back(s.problem.keyframe_poses.size());
    s.problem.keyframe_poses.push_back(s.odometry[i].T_world_body);
  }
  for (size_t i = 0; i < kScans; ++i) {
    const bool wandering = i >= kFloatFrom && i < kFloatTo;
    const double sigma = wandering ? 0.25 : 0.02;
    // The bias rises and falls smoothly over the episode.
    const double shape =
        wandering ? std::sin(M_PI * double(i - kFloatFrom) / double(kFloatTo - kFloatFrom)) : 0;
    const Eigen::Vector3d white(noise(rng), noise(rng), noise(rng));
    optim::RtkObservation obs;
    obs.scan = i;
    obs.mean = truePosition(i) + shape * kFloatBias + (wandering ? 0.02 : sigma) * white;
    obs.covariance = sigma * sigma * Eigen::Matrix3d::Identity();
    obs.wandering = wandering;
    track.rtk.push_back(obs);
  }
  s.problem.tracks.push_back(std::move(track));
  return s;
}

// RMS position error of the corrected scan poses inside the float episode.
double floatEpisodeError(const Scenario& s, const optim::CoarseConfig& config) {
  const auto result = optim::optimizeCoarse(s.problem, config);
  if (!result.ok) return INFINITY;
  const Trajectory poses = optim::correctedScanPoses(s.problem.tracks[0], result.keyframe_poses);
  double sum2 = 0.0;
  for (size_t i = kFloatFrom; i < kFloatTo; ++i)
    sum2 += (poses[i].T_world_body.translation() - truePosition(i)).squaredNorm();
  return std::sqrt(sum2 / double(kFloatTo - kFloatFrom));
}

}  // namespace

class TestCoarse : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void correlatedRtkFactorsWeighAsFewMeasurements() {
    const Scenario s = makeScenario();
    optim::CoarseConfig counted_once;  // the default: correlation windows
    optim::CoarseConfig independent;   // every factor taken as an independent measurement
    independent.rtk_fixed_correlation_s = 0.0, independent.rtk_wander_correlation_s = 0.0;
    const double weighted = floatEpisodeError(s, counted_once);
    const double naive = floatEpisodeError(s, independent);
    qInfo("float-episode RMS error: %.3f m with correlation windows, %.3f m without", weighted,
          naive);
    // Without the windows 200 factors at 0.25 m outweigh the odometry and follow the bias
    // (RMS of the bias ≈ 0.6 m); with them the odometry bridges the episode.
    QVERIFY(naive > 0.4);
    QVERIFY(weighted < 0.5 * naive);
  }

  void fixedEpochsStillPinTheTrajectory() {
    const Scenario s = makeScenario();
    const auto result = optim::optimizeCoarse(s.problem, optim::CoarseConfig{});
    QVERIFY(result.ok);
    const Trajectory poses = optim::correctedScanPoses(s.problem.tracks[0], result.keyframe_poses);
    double worst = 0.0, sum2 = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < kScans; ++i)
      if (i < kFloatFrom - 50 || i >= kFloatTo + 50) {
        const double e = (poses[i].T_world_body.translation() - truePosition(i)).norm();
        worst = std::max(worst, e), sum2 += e * e, ++n;
      }
    const double rms = std::sqrt(sum2 / double(n));
    qInfo("fixed epochs: RMS error %.3f m, largest %.3f m (the odometry drifted %.1f m)", rms,
          worst, (kOdometryScale - 1.0) * kSpeed * double(kScans) / kRate);
    QVERIFY(rms < 0.03);
    QVERIFY(worst < 0.06);
  }

  // The odometry climbs 3 mm per metre that the vehicle does not (a vertical velocity bias)
  // while its attitude is right; RTK sees the true height. The relative-translation factors
  // can explain the slope by pitching every keyframe: only the gravity factor says no.
  void gravityKeepsTheTiltAVerticalBiasWouldCause() {
    auto largestTiltDeg = [](bool gravity_aligned) {
      Scenario s = makeScenario();
      for (size_t i = 0; i < kScans; ++i)
        s.odometry[i].T_world_body.translation().z() += 0.003 * truePosition(i).x();
      for (size_t k = 0; k < s.problem.keyframe_poses.size(); ++k)
        s.problem.keyframe_poses[k] =
            s.odometry[s.problem.tracks[0].keyframe_scans[k]].T_world_body;
      for (auto& obs : s.problem.tracks[0].rtk) obs.wandering = false;  // all fixed here
      optim::CoarseConfig config;
      config.odometry.gravity_aligned = gravity_aligned;
      const auto result = optim::optimizeCoarse(s.problem, config);
      double worst = 0.0;
      for (const auto& T : result.keyframe_poses) {
        const Eigen::Vector3d up = T.linear().transpose() * Eigen::Vector3d::UnitZ();
        worst = std::max(worst, std::acos(std::min(1.0, up.z())) * 180.0 / M_PI);
      }
      return worst;
    };
    const double with_gravity = largestTiltDeg(true), without = largestTiltDeg(false);
    qInfo("largest keyframe tilt: %.3f° with the gravity factor, %.3f° without (slope 0.17°)",
          with_gravity, without);
    QVERIFY(without > 0.05);
    QVERIFY(with_gravity < 0.3 * without);
  }
};

QTEST_GUILESS_MAIN(TestCoarse)
#include "test_coarse.moc"
