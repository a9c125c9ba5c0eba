// The evaluation's truth side: survey truth brought into one project frame, and the GP band's
// coverage of the true positions.
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "eval/gp_coverage.h"
#include "eval/ground_truth.h"

using namespace umf;

namespace {

// A session folder with only ground_truth/: one pose at the truth frame's origin.
io::Session truthOnlySession(const QString& root, const std::string& name,
                             const io::Geodetic& origin) {
  const std::string folder = (root + "/").toStdString() + name;
  std::filesystem::create_directories(folder + "/ground_truth");
  std::ofstream(folder + "/ground_truth/truth.json")
      << "{\"enu_origin\": [" << std::setprecision(12) << origin.lat_deg << ", " << origin.lon_deg
      << ", " << origin.alt_m << "], \"rtk_time_offset_s\": 1.5}\n";
  std::ofstream(folder + "/ground_truth/poses.txt")
      << "100.0 0 0 0 0 0 0 1\n100.2 10 0 0 0 0 0 1\n";
  io::Session s;
  s.folder = folder;
  s.info.name = name;
  return s;
}

rtk::GpPrediction prediction(const Eigen::Vector3d& mean, double sigma, bool in_gap,
                             io::FixType fix = io::FixType::RtkFixed) {
  rtk::GpPrediction p;
  p.mean = mean, p.variance = Eigen::Vector3d::Constant(sigma * sigma);
  p.in_gap = in_gap, p.fix = fix, p.valid = true;
  return p;
}

Trajectory at(const std::vector<Eigen::Vector3d>& positions) {
  Trajectory t;
  for (const auto& p : positions) {
    StampedPose pose;
    pose.T_world_body.translation() = p;
    t.push_back(pose);
  }
  return t;
}

}  // namespace

class TestTruthEval : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void surveyTruthLandsInTheProjectFrame() {
    QTemporaryDir dir;
    const io::Geodetic project{22.5, 113.9, 30.0};
    // Session b's truth frame sits 0.001° north of the project origin: about 110.7 m.
    const std::vector<io::Session> sessions = {
        truthOnlySession(dir.path(), "a", project),
        truthOnlySession(dir.path(), "b", {22.501, 113.9, 30.0})};
    const io::EnuFrame frame(project);
    auto truth = eval::readSurveyTruth(sessions, frame, false);
    QVERIFY2(truth.has_value(), truth ? "" : truth.error().describe().c_str());
    QCOMPARE(truth->poses.size(), size_t(2));
    QVERIFY((truth->poses[0][1].T_world_body.translation() - Eigen::Vector3d(10, 0, 0)).norm() <
            1e-6);
    const Eigen::Vector3d expected = frame.toEnu({22.501, 113.9, 30.0});
    const Eigen::Vector3d got = truth->poses[1][0].T_world_body.translation();
    QVERIFY2((got - expected).norm() < 1e-6, qPrintable(QString::number((got - expected).norm())));
    QVERIFY(std::abs(got.y() - 110.7) < 0.5);
  }

  void surveyTruthWithoutReferenceMapFailsWhenOneIsNeeded() {
    QTemporaryDir dir;
    const std::vector<io::Session> sessions = {truthOnlySession(dir.path(), "a", {22.5, 113.9, 0})};
    auto truth = eval::readSurveyTruth(sessions, io::EnuFrame(io::Geodetic{22.5, 113.9, 0}), true);
    QVERIFY(!truth);
    QVERIFY(truth.error().path.find("map.pcd") != std::string::npos);
  }

  void missingTruthNamesTheFile() {
    io::Session s;
    s.folder = "/nonexistent/flight";
    auto truth = eval::readSurveyTruth({s}, io::EnuFrame(io::Geodetic{}), false);
    QVERIFY(!truth);
    QVERIFY(truth.error().path.find("/nonexistent/flight/ground_truth/truth.json") !=
            std::string::npos);
  }

  void coverageCountsAxesInsideTheBandPerKind() {
    // σ = 0.1 m: truth 0.15 m off on x (inside 2σ), then 0.25 m off on x (outside), then in a
    // dropout exactly on the mean.
    const std::vector<rtk::GpPrediction> predictions = {
        prediction({0, 0, 0}, 0.1, false), prediction({1, 0, 0}, 0.1, false),
        prediction({2, 0, 0}, 0.3, true, io::FixType::RtkFloat)};
    const auto cover = eval::gpCoverage(predictions, at({{0.15, 0, 0}, {1.25, 0, 0}, {2, 0, 0}}));
    QCOMPARE(cover.by_kind.at("fixed").axes, size_t(6));
    QCOMPARE(cover.by_kind.at("fixed").inside, size_t(5));
    QCOMPARE(cover.by_kind.at("dropout").inside, size_t(3));
    QVERIFY(std::abs(cover.coverage_2sigma - 8.0 / 9.0) < 1e-12);
    QCOMPARE(cover.in_gap, size_t(1));
    QVERIFY(std::abs(cover.mean_h_variance_gap_m2 - 0.09) < 1e-12);
    QVERIFY(std::abs(cover.mean_h_variance_outside_m2 - 0.01) < 1e-12);
  }
};

QTEST_APPLESS_MAIN(TestTruthEval)
#include "test_truth_eval.moc"
