#include <QtTest>
#include <filesystem>

#include "io/pcd.h"
#include "io/rtk.h"
#include "io/tum.h"

using namespace umf;

// Real public files from ../shared/data/real (see its SOURCES.md), read by our importers.
class TestRealData : public QObject {
  Q_OBJECT
  std::string real_ = std::string(UMF_SHARED_DIR) + "/data/real/";

 private Q_SLOTS:
  void init() {
    if (!std::filesystem::exists(real_))
      QSKIP(qPrintable(
          QStringLiteral("shared real data absent at %1").arg(QString::fromStdString(real_))));
  }

  void pclAsciiAndCompressedPcds() {
    auto bunny = io::readPcd(real_ + "pcl/bunny.pcd");
    QVERIFY2(bunny, bunny ? "" : bunny.error().describe().c_str());
    QCOMPARE(bunny->size(), size_t(397));
    QVERIFY(std::abs(bunny->points[0].x() - 0.0054216f) < 1e-6f);
    auto milk = io::readPcd(real_ + "pcl/milk.pcd");
    QVERIFY2(milk, milk ? "" : milk.error().describe().c_str());
    QCOMPARE(milk->size(), size_t(13704));
    auto turtle = io::readPcd(real_ + "pcl/cturtle.pcd");
    QVERIFY(turtle);
    QCOMPARE(turtle->size(), size_t(167198));
    QVERIFY(turtle->hasIntensity());
    auto color = io::readPcd(real_ + "pcl/milk_color.pcd");
    QVERIFY(color && color->hasRgb());
  }

  void realLidarBinaryPcds() {
    auto a = io::readPcd(real_ + "fast_gicp/251370668.pcd");
    QVERIFY(a);
    QCOMPARE(a->size(), size_t(69088));
    QVERIFY(a->hasIntensity());
    auto balm = io::readPcd(real_ + "balm_realworld/full100.pcd");
    QVERIFY2(balm, balm ? "" : balm.error().describe().c_str());
    QVERIFY(balm->size() > 60000);
  }

  void ubloxNmeaWithGst() {
    auto r = io::readNmea(real_ + "gpsd/ublox-zed-f9p-nmea.log");
    QVERIFY2(r, r ? "" : r.error().describe().c_str());
    QCOMPARE(r->samples.size(), size_t(29));
    QCOMPARE(r->bad_checksums, 0);
    const auto& first = r->samples.front();
    QCOMPARE(first.t_s, 1555029596.0);  // 2019-04-12T00:39:56Z (gpsd's .chk)
    QVERIFY(std::abs(first.position.lat_deg - (-(45 + 52.65403 / 60))) < 1e-9);
    QVERIFY(std::abs(first.position.lon_deg - (170 + 30.00668 / 60)) < 1e-9);
    QVERIFY(std::abs(first.position.alt_m - (14.2 + 1.8)) < 1e-9);
    QCOMPARE(first.fix, io::FixType::Single);
    QVERIFY(first.sigma_reported);
    QVERIFY(std::abs(first.sigma_h_m - std::sqrt(0.5 * (2.3 * 2.3 + 3.5 * 3.5))) < 1e-9);
    QCOMPARE(first.sigma_v_m, 4.0);
  }

  void trimbleRtkFixWithoutGst() {
    auto r = io::readNmea(real_ + "gpsd/nmea-rtk.log");
    QVERIFY(r);
    QVERIFY(r->samples.size() > 100);
    int fixed = 0, dgnss = 0;
    for (const auto& s : r->samples) {
      fixed += s.fix == io::FixType::RtkFixed;
      dgnss += s.fix == io::FixType::Dgnss;
      QVERIFY(!s.sigma_reported);
    }
    QVERIFY(fixed > 0 && dgnss > 0);
  }

  void tumTrajectories() {
    auto gt = io::readTum(real_ + "evo/freiburg1_xyz-groundtruth.txt");
    QVERIFY2(gt, gt ? "" : gt.error().describe().c_str());
    QVERIFY(gt->size() > 2000);
    auto continuous = io::readTum(real_ + "gtsam_points/continuous/traj.txt");
    QVERIFY(continuous);
    QCOMPARE(continuous->size(), size_t(2380));
  }
};

QTEST_APPLESS_MAIN(TestRealData)
#include "test_real_data.moc"
