// The fine stage on a hand-made scene: two sessions fly over a floor and two walls; the coarse
// result left the second session 8 cm high and 6 cm east. The plane factors must bring the two
// sessions onto the same planes, every kept step must leave the map thinner, and the step
// halving must interpolate between the poses it is given.
#include <oneapi/tbb/global_control.h>

#include <QtTest>
#include <random>

#include "optim/fine.h"

using namespace umf;

namespace {

// Points on the floor and the walls x = 0 and y = 60 of a 60 m square, 0.01 m noise; the
// floor z = curvature · r², r from the square's centre (0: flat).
std::vector<Eigen::Vector3d> scenePoints(double curvature) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 60.0), h(0.0, 20.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 60000; ++i) {
    const double x = u(rng), y = u(rng);
    points.emplace_back(x, y, curvature * ((x - 30) * (x - 30) + (y - 30) * (y - 30)) + noise(rng));
  }
  for (int i = 0; i < 20000; ++i) points.emplace_back(noise(rng), u(rng), h(rng));
  for (int i = 0; i < 20000; ++i) points.emplace_back(u(rng), 60.0 + noise(rng), h(rng));
  return points;
}

struct Scene {
  std::vector<Trajectory> odometry;                  // per session, true poses
  std::vector<std::vector<Eigen::Vector3f>> clouds;  // per keyframe, body frame
  std::vector<Eigen::Isometry3d> truth;              // per keyframe
  optim::Problem problem;
};

// Session s flies a line at 30 m height; its keyframes see the points within 35 m.
Scene makeScene(const Eigen::Vector3d& second_session_error, double curvature = 0.0) {
  Scene scene;
  const auto points = scenePoints(curvature);
  scene.odometry.resize(2);
  for (int s = 0; s < 2; ++s) {
    optim::Track track;
    track.session = s;
    for (int i = 0; i < 60; ++i) {
      StampedPose p;
      p.t_s = 0.1 * i;
      p.T_world_body.translation() = s == 0 ? Eigen::Vector3d(5.0 + 0.8 * i, 30.0, 30.0)
                                            : Eigen::Vector3d(30.0, 5.0 + 0.8 * i, 30.0);
      scene.odometry[size_t(s)].push_back(p);
    }
    for (size_t i = 0; i < 60; i += 10) {
      const Eigen::Isometry3d T = scene.odometry[size_t(s)][i].T_world_body;
      std::vector<Eigen::Vector3f> cloud;
      for (const auto& p : points)
        if ((p - T.translation()).norm() < 45.0) cloud.push_back((T.inverse() * p).cast<float>());
      track.keyframe_scans.push_back(i);
      track.keyframes.push_back(scene.truth.size());
      scene.truth.push_back(T);
      Eigen::Isometry3d start = T;
      if (s == 1) start.translation() += second_session_error;
      scene.problem.keyframe_poses.push_back(start);
      scene.clouds.push_back(std::move(cloud));
    }
    scene.problem.tracks.push_back(std::move(track));
  }
  for (size_t s = 0; s < 2; ++s) scene.problem.tracks[s].odometry = &scene.odometry[s];
  for (const auto& cloud : scene.clouds)
    scene.problem.frames.push_back({&cloud, Eigen::Isometry3f::Identity()});
  return scene;
}

// The sessions' mutual offset: the second session's mean position error minus the first's
// (without RTK the planes make the sessions agree; the gauge holds one keyframe only, and the
// first session's other keyframes may move within their odometry noise).
double mutualOffset(const Scene& scene, const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Vector3d mean[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (size_t s = 0; s < 2; ++s) {
    const auto& keyframes = scene.problem.tracks[s].keyframes;
    for (size_t k : keyframes) mean[s] += poses[k].translation() - scene.truth[k].translation();
    mean[s] /= double(keyframes.size());
  }
  return (mean[1] - mean[0]).norm();
}

}  // namespace

class TestFine : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void planesBringTheSessionsOntoOnePlaneSet() {
    const Scene scene = makeScene({0.06, 0.0, 0.08});
    optim::FineConfig config;
    config.map_points_per_frame = 8000;
    const double before = mutualOffset(scene, scene.problem.keyframe_poses);
    optim::FineStepper stepper(scene.problem, scene.problem.keyframe_poses, config,
                               optim::CoarseConfig{});
    double thickness = optim::planeMapThickness(scene.problem, scene.problem.keyframe_poses,
                                                config.planarity_start_m, config);
    const double start_thickness = thickness;
    int kept = 0;
    while (!stepper.done()) {
      const double planarity = stepper.planarity();
      const double previous =
          optim::planeMapThickness(scene.problem, stepper.poses(), planarity, config);
      const auto step = stepper.step();
      if (!step.ok) break;
      ++kept;
      // A kept step never thickens the map at the threshold it was solved at.
      QVERIFY2(step.mean_thickness_m <= previous + 1e-12, step.message.c_str());
      thickness = step.mean_thickness_m;
    }
    const double after = mutualOffset(scene, stepper.poses());

    qInfo(
        "sessions' mutual offset: %.3f m before, %.4f m after %d kept steps; thickness %.4f -> "
        "%.4f m",
        before, after, kept, start_thickness, thickness);
    QVERIFY(kept >= 1);
    QVERIFY(after < 0.01);
    QVERIFY(thickness < 0.5 * start_thickness);
  }

  // Gently curved ground (1.8 m higher at the corners than in the middle) is many planes,
  // not one: region growing must not merge it into a single tilted plane the frames would be
  // bent onto. Sessions that start at the truth stay there.
  void curvedGroundDoesNotBendTheSessions() {
    const Scene scene = makeScene(Eigen::Vector3d::Zero(), 0.001);
    optim::FineConfig config;
    config.map_points_per_frame = 8000;
    size_t planes = 0;
    optim::planeMapThickness(scene.problem, scene.problem.keyframe_poses, config.planarity_end_m,
                             config, &planes);
    const auto steps = optim::optimizeFine(scene.problem, scene.problem.keyframe_poses, config,
                                           optim::CoarseConfig{});
    QVERIFY(!steps.empty());
    const auto& poses = steps.back().keyframe_poses;
    double worst = 0.0;
    for (size_t k = 0; k < poses.size(); ++k)
      worst = std::max(worst, (poses[k].translation() - scene.truth[k].translation()).norm());
    qInfo(
        "curved ground: %zu plane clusters at %.2f m; largest keyframe move %.4f m after %zu steps",
        planes, config.planarity_end_m, worst, steps.size());
    // Merged only while the union stays a plane: 17 clusters (5 when any coplanar neighbours
    // merged: the floor one curved "plane", 1.8 m thick).
    QVERIFY(planes >= 10);
    QVERIFY(worst < 0.01);
  }

  // The plane map and the frames' factors are built on both cores; the leaves are numbered in
  // key order, so one thread and two give the same map and the same solve to the bit.
  void oneThreadAndTwoGiveTheSameStep() {
    const Scene scene = makeScene({0.06, 0.0, 0.08});
    optim::FineConfig config;
    config.map_points_per_frame = 8000;
    auto firstStep = [&] {
      optim::FineStepper stepper(scene.problem, scene.problem.keyframe_poses, config,
                                 optim::CoarseConfig{});
      return stepper.step();
    };
    const auto parallel = firstStep();
    optim::StepResult serial;
    {
      oneapi::tbb::global_control one(oneapi::tbb::global_control::max_allowed_parallelism, 1);
      serial = firstStep();
    }
    QVERIFY(parallel.ok && serial.ok);
    qInfo("first step: %zu planes, %zu plane points, thickness %.5f m", parallel.planes,
          parallel.plane_points, parallel.mean_thickness_m);
    QVERIFY(parallel.planes > 0);
    QCOMPARE(parallel.planes, serial.planes);
    QCOMPARE(parallel.plane_points, serial.plane_points);
    QCOMPARE(parallel.mean_thickness_m, serial.mean_thickness_m);
    QCOMPARE(parallel.cost_after, serial.cost_after);
    for (size_t k = 0; k < parallel.keyframe_poses.size(); ++k)
      QVERIFY(parallel.keyframe_poses[k].matrix() == serial.keyframe_poses[k].matrix());
  }

  void stepHalvingInterpolatesThePoses() {
    std::vector<Eigen::Isometry3d> from(1, Eigen::Isometry3d::Identity()), to = from;
    to[0].linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    to[0].translation() = Eigen::Vector3d(2.0, -4.0, 1.0);
    const auto half = optim::interpolatePoses(from, to, 0.5);
    QVERIFY(half[0].translation().isApprox(Eigen::Vector3d(1.0, -2.0, 0.5)));
    QCOMPARE(Eigen::AngleAxisd(half[0].linear()).angle(), 0.2);
    QVERIFY(optim::interpolatePoses(from, to, 0.0)[0].isApprox(from[0]));
    QVERIFY(optim::interpolatePoses(from, to, 1.0)[0].isApprox(to[0]));
  }
};

QTEST_GUILESS_MAIN(TestFine)
#include "test_fine.moc"
