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

// Every `stride`-th scan of the scenario's odometry a keyframe of `track`, at its odometry pose.
void addKeyframes(Scenario& s, optim::Track& track, size_t stride) {
  for (size_t i = 0; i < s.odometry.size(); i += stride) {
    track.keyframe_scans.push_back(i);
    track.keyframes.push_back(s.problem.keyframe_poses.size());
    s.problem.keyframe_poses.push_back(s.odometry[i].T_world_body);
  }
}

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
  addKeyframes(s, track, 20);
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

// A lawn-mower flight: 60 m strips 20 m apart, flown back and forth at 8 m/s, joined by
// half-circle turns; position and heading at time t.
struct Mower {
  static constexpr double kStrip = 60.0, kRadius = 10.0;
  static double period() { return (kStrip + M_PI * kRadius) / kSpeed; }
  static Eigen::Isometry3d pose(double t) {
    const double leg = kStrip / kSpeed;
    const int k = int(std::floor(t / period()));
    const double u = t - k * period();
    const double y0 = 2.0 * kRadius * k, dir = (k % 2 == 0) ? 1.0 : -1.0;
    const double x_start = dir > 0 ? 0.0 : kStrip;
    Eigen::Vector3d p;
    double yaw;
    if (u < leg) {
      p = {x_start + dir * kSpeed * u, y0, 50.0}, yaw = dir > 0 ? 0.0 : M_PI;
    } else {  // the turn about (x_end, y0 + R), counter-clockwise at the east end
      const double a = (u - leg) * kSpeed / kRadius;  // angle travelled
      const double x_end = x_start + dir * kStrip;
      p = {x_end + dir * kRadius * std::sin(a), y0 + kRadius - kRadius * std::cos(a), 50.0};
      yaw = (dir > 0 ? 0.0 : M_PI) + dir * a;
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = p;
    return T;
  }
};

// The mower flown for `seconds`, odometry 0.3 % long with a yaw drift of 0.5°/min, RTK fixed
// at 2 cm but timed `clock_error_s` late: each scan gets the position of t + clock_error_s.
Scenario makeMowerScenario(double clock_error_s, double seconds) {
  Scenario s;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const size_t scans = size_t(seconds * kRate);
  const Eigen::Vector3d start = Mower::pose(0.0).translation();
  for (size_t i = 0; i < scans; ++i) {
    const double t = double(i) / kRate;
    const Eigen::Isometry3d truth = Mower::pose(t);
    const Eigen::AngleAxisd drift(0.5 * M_PI / 180.0 * t / 60.0, Eigen::Vector3d::UnitZ());
    StampedPose p;
    p.t_s = t;
    p.T_world_body.linear() = drift * truth.linear();
    p.T_world_body.translation() = start + drift * (kOdometryScale * (truth.translation() - start));
    s.odometry.push_back(p);
  }
  optim::Track track;
  track.odometry = &s.odometry;
  addKeyframes(s, track, 10);
  for (size_t i = 0; i < scans; ++i) {
    const double t = double(i) / kRate;
    optim::RtkObservation obs;
    obs.scan = i;
    obs.mean = Mower::pose(t + clock_error_s).translation() +
               0.02 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    obs.velocity =
        (Mower::pose(t + 0.05).translation() - Mower::pose(t - 0.05).translation()) / 0.1;
    obs.covariance = 0.02 * 0.02 * Eigen::Matrix3d::Identity();
    track.rtk.push_back(obs);
  }
  track.clock_sigma_s = 0.03;
  s.problem.tracks.push_back(std::move(track));
  return s;
}

double trackError(const Scenario& s, const optim::StepResult& result) {
  const Trajectory poses = optim::correctedScanPoses(s.problem.tracks[0], result.keyframe_poses);
  double sum2 = 0.0;
  for (size_t i = 0; i < poses.size(); ++i)
    sum2 += (poses[i].T_world_body.translation() - Mower::pose(poses[i].t_s).translation())
                .squaredNorm();
  return std::sqrt(sum2 / double(poses.size()));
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
  // RTK timed 40 ms late moves every strip 0.32 m along its direction of flight, opposite
  // ways on the outbound and return strips; the odometry holds the strips' spacing through
  // the turns, so the graph sees the shift as a clock error and takes it out.
  void coarseGraphCorrectsTheClockOffset() {
    const double error_s = 0.04, seconds = 120.0;
    const Scenario s = makeMowerScenario(error_s, seconds);
    optim::CoarseConfig estimating, held;
    held.estimate_clock_correction = false;
    const auto corrected = optim::optimizeCoarse(s.problem, estimating);
    const auto uncorrected = optim::optimizeCoarse(s.problem, held);
    QVERIFY(corrected.ok && uncorrected.ok);
    QCOMPARE(corrected.clock_estimated.size(), size_t(1));
    QVERIFY(corrected.clock_estimated[0]);
    QVERIFY(!uncorrected.clock_estimated[0]);
    const double correction = corrected.clock_corrections_s[0];
    const double e_corrected = trackError(s, corrected);
    const double e_held = trackError(s, uncorrected);
    qInfo("clock correction %.1f ms (error %.0f ms); track RMS %.3f m corrected, %.3f m held",
          1e3 * correction, 1e3 * error_s, e_corrected, e_held);
    QVERIFY(std::abs(correction - error_s) < 0.004);
    QCOMPARE(uncorrected.clock_corrections_s[0], 0.0);
    QVERIFY(e_corrected < 0.05);
    QVERIFY(e_held > 2.0 * e_corrected);
  }

  // On a correctly timed RTK the estimate stays within the graph's own bias, so the offset
  // is held where the RTK stage put it: the result is that of a graph that never estimated it.
  void correctClockIsLeftAlone() {
    const Scenario s = makeMowerScenario(0.0, 120.0);
    optim::CoarseConfig no_deadband, held;
    no_deadband.min_clock_correction_s = 0.0;
    held.estimate_clock_correction = false;
    const auto estimated = optim::optimizeCoarse(s.problem, no_deadband);
    const auto result = optim::optimizeCoarse(s.problem, optim::CoarseConfig{});
    const auto never = optim::optimizeCoarse(s.problem, held);
    QVERIFY(estimated.ok && result.ok && never.ok);
    qInfo("clock correction on a right clock: %.2f ms estimated, %.2f ms kept",
          1e3 * estimated.clock_corrections_s[0], 1e3 * result.clock_corrections_s[0]);
    QVERIFY(estimated.clock_estimated[0]);
    QVERIFY(std::abs(estimated.clock_corrections_s[0]) < 0.003);
    QVERIFY(!result.clock_estimated[0]);
    QCOMPARE(result.clock_corrections_s[0], 0.0);
    for (size_t k = 0; k < result.keyframe_poses.size(); ++k)
      QVERIFY(result.keyframe_poses[k].isApprox(never.keyframe_poses[k], 1e-12));
    QVERIFY(trackError(s, result) < 0.05);
  }

  // A loop's translation σ per direction: a well-posed ICP gives back its axes' σ; a flat
  // ground pins the height only, whichever way the loop's frame is turned, and leaves the two
  // horizontal directions to the regularisation floor.
  void translationSigmasShowFlatGroundSlack() {
    Matrix6d diagonal = Matrix6d::Zero();
    diagonal.diagonal() << 1 / (0.04 * 0.04), 1 / (0.01 * 0.01), 1 / (0.02 * 0.02), 1e4, 1e4, 1e4;
    const Eigen::Vector3d axes = optim::translationSigmas(diagonal).value();
    QVERIFY((axes - Eigen::Vector3d(0.01, 0.02, 0.04)).cwiseAbs().maxCoeff() < 1e-6);

    // Point-to-plane rows [n; p × n] of a 21 × 21 grid on a ground plane seen from a frame
    // pitched by 85° (the simulator's body frame): only height and tilt are observed.
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(85.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d normal = R * Eigen::Vector3d::UnitZ();
    Matrix6d flat = Matrix6d::Zero();
    for (int i = -10; i <= 10; ++i)
      for (int j = -10; j <= 10; ++j) {
        const Eigen::Vector3d p = R * Eigen::Vector3d(2.0 * i, 2.0 * j, 0.0);
        Eigen::Matrix<double, 6, 1> row;
        row << normal, p.cross(normal);
        flat += row * row.transpose() / (0.05 * 0.05);
      }
    const Eigen::Vector3d sigma = optim::translationSigmas(flat).value();
    QVERIFY(!optim::translationSigmas(Matrix6d::Zero()));  // an unmeasured loop has none
    qInfo("flat ground: translation σ %.4f, %.1f, %.1f m", sigma.x(), sigma.y(), sigma.z());
    QVERIFY(std::abs(sigma.x() - 0.05 / std::sqrt(441.0)) < 1e-4);
    // The horizontal σ is the floor's alone: 1e-6 of the largest diagonal (the tilt's).
    const double floor_sigma = 1.0 / std::sqrt(1e-6 * flat.diagonal().maxCoeff());
    QVERIFY(std::abs(sigma.y() / floor_sigma - 1.0) < 1e-3);
    QVERIFY(std::abs(sigma.z() / floor_sigma - 1.0) < 1e-3);
  }
};

QTEST_GUILESS_MAIN(TestCoarse)
#include "test_coarse.moc"
