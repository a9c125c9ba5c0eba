#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/geo.h"
#include "io/pcd.h"
#include "io/session.h"
#include "io/tum.h"
#include "sim/presets.h"
#include "sim/survey.h"

using namespace umf;

// Simulates the `small` preset once and checks what it wrote against its own ground truth.
class TestSurvey : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  sim::SurveyResult result_;

 private Q_SLOTS:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    auto result =
        sim::simulateSurvey(*sim::preset("small"), {.seed = 5}, dir_.path().toStdString());
    QVERIFY2(result, result ? "" : result.error().describe().c_str());
    result_ = *result;
  }

  void writesFourSessionsThatImportBack() {
    QCOMPARE(result_.sessions.size(), size_t(4));
    for (const auto& s : result_.sessions) {
      auto session = io::loadSession(s.folder);
      QVERIFY2(session, session ? "" : session.error().describe().c_str());
      QCOMPARE(session->poses.size(), s.scans);
      QCOMPARE(session->scanCount(), s.scans);
      QCOMPARE(session->rtk.size(), s.rtk_samples);
      QCOMPARE(session->info.id, s.id);
      QCOMPARE(session->info.name, s.name);
      QVERIFY(session->warnings.empty());
    }
  }

  void rawOdometryDriftsByMetres() {
    double worst = 0.0;
    for (const auto& s : result_.sessions) worst = std::max(worst, s.raw_ate_max_m);
    QVERIFY2(worst > 1.0, qPrintable(QString::number(worst)));
    for (const auto& s : result_.sessions) QVERIFY(s.raw_ate_m > 0.1 && s.raw_ate_m < 20.0);
  }

  void scansLandOnTheReferenceMapWithTruePoses() {
    const auto& s = result_.sessions.front();
    auto session = io::loadSession(s.folder);
    auto truth = io::readTum(s.folder + "/ground_truth/poses.txt");
    QVERIFY(truth);
    auto reference = io::readPcd(s.folder + "/ground_truth/map.pcd");
    QVERIFY(reference && reference->size() > 10000);
    auto scan = io::loadScan(*session, 300);
    QVERIFY(scan && scan->size() > 3000);
    const Eigen::Isometry3f T = (*truth)[300].T_world_body.cast<float>();
    // Every scan point is within 40 cm of some reference point (the reference is a 0.2 m
    // voxel map of noise-free returns of this session).
    std::unordered_map<int64_t, std::vector<Eigen::Vector3f>> grid;
    auto key = [](const Eigen::Vector3f& p) {
      return (int64_t(std::floor(p.x())) & 0xfffff) << 40 |
             (int64_t(std::floor(p.y())) & 0xfffff) << 20 | (int64_t(std::floor(p.z())) & 0xfffff);
    };
    for (const auto& p : reference->points) grid[key(p)].push_back(p);
    int matched = 0;
    for (size_t i = 0; i < scan->size(); i += 10) {
      const Eigen::Vector3f w = T * scan->points[i];
      float best = 1e9f;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto it = grid.find(key(w + Eigen::Vector3f(dx, dy, dz)));
            if (it == grid.end()) continue;
            for (const auto& q : it->second) best = std::min(best, (q - w).norm());
          }
      if (best < 0.4f) ++matched;
    }
    const int tested = int((scan->size() + 9) / 10);
    QVERIFY2(matched > tested * 9 / 10,
             qPrintable(QStringLiteral("%1 of %2").arg(matched).arg(tested)));
  }

  void rtkIsOnItsOwnClockWithHonestSigma() {
    const auto& s = result_.sessions[1];
    auto session = io::loadSession(s.folder);
    auto truth = io::readTum(s.folder + "/ground_truth/poses.txt");
    std::ifstream in(s.folder + "/ground_truth/truth.json");
    const auto j = nlohmann::json::parse(in);
    const double offset = j["rtk_time_offset_s"];
    QCOMPARE(offset, s.rtk_time_offset_s);
    QVERIFY(offset > 18.05 && offset < 18.5);
    const auto o = j["enu_origin"];
    const io::EnuFrame enu({o[0], o[1], o[2]});
    // Normalised errors of fixed samples against the truth interpolated at t_rtk + offset.
    double sum_sq = 0.0;
    int n = 0, fixed = 0, other = 0;
    for (const auto& r : session->rtk) {
      r.fix == io::FixType::RtkFixed ? ++fixed : ++other;
      if (r.fix != io::FixType::RtkFixed) continue;
      const double t = r.t_s + offset;
      auto it = std::lower_bound(truth->begin(), truth->end(), t,
                                 [](const StampedPose& p, double v) { return p.t_s < v; });
      if (it == truth->begin() || it == truth->end()) continue;
      const auto& a = *(it - 1);
      const double w = (t - a.t_s) / (it->t_s - a.t_s);
      const Eigen::Vector3d p =
          (1 - w) * a.T_world_body.translation() + w * it->T_world_body.translation();
      const Eigen::Vector3d e = enu.toEnu(r.position) - p;
      sum_sq += (e.x() * e.x() + e.y() * e.y()) / (r.sigma_h_m * r.sigma_h_m);
      ++n;
    }
    QVERIFY(n > 100);
    const double chi2_per_axis = sum_sq / (2.0 * n);
    QVERIFY2(chi2_per_axis > 0.6 && chi2_per_axis < 1.6,
             qPrintable(QString::number(chi2_per_axis)));
    QVERIFY(fixed > other);
  }

  void scaledPresetsKeepTheDensityAndTheSurveyHasItsSize() {
    const auto small = *sim::preset("small");
    const auto x4 = sim::scaledPreset(small, 4.0);
    QVERIFY(x4);
    QCOMPARE(x4->flight.block_m, 2.0 * small.flight.block_m);
    QCOMPARE(x4->scene.half_extent_m, 2.0 * small.scene.half_extent_m);
    QCOMPARE(x4->flight.max_duration_s, 4.0 * small.flight.max_duration_s);
    QCOMPARE(x4->scene.buildings, 4 * small.scene.buildings);
    QCOMPARE(x4->scene.trees, 4 * small.scene.trees);
    QCOMPARE(x4->flight.points_per_second, small.flight.points_per_second);
    QCOMPARE(x4->flight.altitude_m, small.flight.altitude_m);
    QCOMPARE(x4->name, std::string("small-x4"));
    for (double bad : {0.0, -1.0, double(NAN), 1e3}) QVERIFY(!sim::scaledPreset(small, bad));
    // The benchmark preset: four 4-minute flights of 24 k-point scans at 5 Hz, 115 M points.
    const auto survey = sim::preset("survey");
    QVERIFY(survey);
    const auto& f = survey->flight;
    QCOMPARE(f.points_per_second / f.scan_rate_hz, 24000.0);
    const double points = survey->flight.max_duration_s * f.points_per_second * 4;
    QVERIFY(points > 110e6 && points < 120e6);
    const auto names = sim::presetNames();
    QVERIFY(std::find(names.begin(), names.end(), "survey") == names.end());  // not in "all"
  }

  void deterministicForASeed() {
    QTemporaryDir again;
    sim::SurveyOptions options{.seed = 5, .sessions = 1, .write_reference_map = false};
    auto a = sim::simulateSurvey(*sim::preset("small"), options, again.path().toStdString());
    QVERIFY(a);
    QCOMPARE(a->sessions[0].points, result_.sessions[0].points);
    QCOMPARE(a->sessions[0].raw_ate_m, result_.sessions[0].raw_ate_m);
    QCOMPARE(a->sessions[0].rtk_time_offset_s, result_.sessions[0].rtk_time_offset_s);
  }
};

QTEST_APPLESS_MAIN(TestSurvey)
#include "test_survey.moc"
