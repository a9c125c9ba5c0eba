#include <QTemporaryDir>
#include <QtTest>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "io/pcd.h"
#include "io/rtk.h"
#include "io/session.h"
#include "io/time_base.h"
#include "io/tum.h"

using namespace umf;
namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

PointCloud square(int n) {
  PointCloud c;
  for (int i = 0; i < n; ++i) {
    c.points.emplace_back(float(i), float(i % 7), 0.5f * float(i % 3));
    c.intensity.push_back(float(i % 255));
  }
  return c;
}

// A valid three-scan session folder; tests then break one thing each.
fs::path makeSession(const fs::path& root, const std::string& name = "s") {
  const fs::path folder = root / name;
  writeText(folder / "poses.txt",
            "# t tx ty tz qx qy qz qw\n"
            "100.000000 0 0 0 0 0 0 1\n"
            "100.100000 1 0 0 0 0 0 1\n"
            "100.200000 2 0 0 0 0 0.7071068 0.7071068\n");
  fs::create_directories(folder / "scans");
  for (const char* t : {"100.000000", "100.100000", "100.200000"})
    io::writePcd((folder / "scans" / (std::string(t) + ".pcd")).string(), square(50));
  writeText(folder / "rtk.csv",
            "t,lat,lon,alt,sigma_h,sigma_v,fix\n"
            "80.0,22.5,113.9,40.0,0.02,0.03,4\n"
            "80.2,22.5000001,113.9,40.0,0.02,0.03,4\n");
  return folder;
}

QString messageOf(const Error& e) {
  return QString::fromStdString(e.describe());
}

}  // namespace

class TestImport : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root() const { return tmp_.path().toStdString(); }

 private Q_SLOTS:
  // The calendar arithmetic against libc's timegm on every day from 1970 to 2100, and the
  // GPS - UTC steps on both sides of their dates.
  void datesAndLeapSecondsMatchTheCalendar() {
    for (int year = 1970; year <= 2100; ++year)
      for (int month = 1; month <= 12; ++month)
        for (int day = 1; day <= 31; ++day) {
          std::tm t{};
          t.tm_year = year - 1900, t.tm_mon = month - 1, t.tm_mday = day;
          const double expected = double(timegm(&t));
          if (t.tm_mday != day) continue;  // 31 April and the like
          QCOMPARE(io::unixOfDate(year, month, day), expected);
        }
    QCOMPARE(io::gpsLeapSeconds(io::unixOfDate(1980, 1, 6)), 0);
    QCOMPARE(io::gpsLeapSeconds(io::unixOfDate(1981, 7, 1) - 1.0), 0);
    QCOMPARE(io::gpsLeapSeconds(io::unixOfDate(1981, 7, 1)), 1);
    QCOMPARE(io::gpsLeapSeconds(io::unixOfDate(2016, 12, 31) + 86399.5), 17);
    QCOMPARE(io::gpsLeapSeconds(io::unixOfDate(2017, 1, 1)), 18);
    QCOMPARE(io::gpsLeapSeconds(1765000000.0), 18);
  }

  void validSessionImports() {
    auto s = io::loadSession(makeSession(root(), "valid").string());
    QVERIFY2(s, s ? "" : s.error().describe().c_str());
    QCOMPARE(s->poses.size(), size_t(3));
    QCOMPARE(s->scanCount(), size_t(3));
    QCOMPARE(s->rtk.size(), size_t(2));
    QCOMPARE(s->info.name, std::string("valid"));
    auto scan = io::loadScan(*s, 2);
    QVERIFY(scan);
    QCOMPARE(scan->size(), size_t(50));
  }

  void missingFolderAndPoses() {
    auto s = io::loadSession((root() / "nothing").string());
    QVERIFY(!s);
    QVERIFY(messageOf(s.error()).contains("no such session folder"));
    fs::create_directories(root() / "empty");
    s = io::loadSession((root() / "empty").string());
    QVERIFY(!s);
    QVERIFY(messageOf(s.error()).contains("not a session folder"));
    auto t = io::readTum((root() / "absent.txt").string());
    QVERIFY(!t);
    QCOMPARE(t.error().code, ErrorCode::FileNotFound);
    QVERIFY(messageOf(t.error()).contains("absent.txt: no such file"));
  }

  void nanPoseNamesTheLine() {
    writeText(root() / "nan.txt", "1 0 0 0 0 0 0 1\n2 nan 0 0 0 0 0 1\n");
    auto t = io::readTum((root() / "nan.txt").string());
    QVERIFY(!t);
    QCOMPARE(t.error().code, ErrorCode::NonFinite);
    QCOMPARE(t.error().line, int64_t(2));
    QVERIFY(messageOf(t.error()).contains("nan.txt:2: field 2 is nan"));
  }

  void nonUnitQuaternion() {
    writeText(root() / "q.txt", "1 0 0 0 0 0 0 2\n");
    auto t = io::readTum((root() / "q.txt").string());
    QVERIFY(!t);
    QCOMPARE(t.error().code, ErrorCode::NonUnitQuaternion);
    QVERIFY(messageOf(t.error()).contains("q.txt:1: quaternion norm is 2.000000, expected 1"));
  }

  void backwardsTime() {
    writeText(root() / "back.txt", "1 0 0 0 0 0 0 1\n3 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n");
    auto t = io::readTum((root() / "back.txt").string());
    QVERIFY(!t);
    QCOMPARE(t.error().code, ErrorCode::NonIncreasingTime);
    QVERIFY(messageOf(t.error()).contains(
        "back.txt:3: timestamp 2.000000 is not after the previous 3.000000"));
  }

  void shortAndNonNumericLines() {
    writeText(root() / "short.txt", "1 0 0 0 0 0 0 1\n2 0 0\n");
    auto t = io::readTum((root() / "short.txt").string());
    QVERIFY(!t);
    QVERIFY(messageOf(t.error()).contains("short.txt:2: expected 8 fields"));
    writeText(root() / "word.txt", "1 0 zero 0 0 0 0 1\n");
    t = io::readTum((root() / "word.txt").string());
    QVERIFY(messageOf(t.error()).contains("word.txt:1: field 3 'zero' is not a number"));
  }

  void badPcdHeader() {
    writeText(root() / "bad.pcd",
              "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS "
              "1\nDATA ascii\n1 2\n");
    auto c = io::readPcd((root() / "bad.pcd").string());
    QVERIFY(!c);
    QCOMPARE(c.error().code, ErrorCode::BadHeader);
    QVERIFY(messageOf(c.error()).contains("bad.pcd: no 'z' field"));
    writeText(root() / "keyword.pcd", "VERSION 0.7\nCOLOR red\n");
    c = io::readPcd((root() / "keyword.pcd").string());
    QVERIFY(messageOf(c.error()).contains("keyword.pcd:2: unknown header keyword 'COLOR'"));
  }

  void truncatedBinaryPcd() {
    const auto path = (root() / "trunc.pcd").string();
    QVERIFY(io::writePcd(path, square(1000)));
    fs::resize_file(path, fs::file_size(path) - 100);
    auto c = io::readPcd(path);
    QVERIFY(!c);
    QCOMPARE(c.error().code, ErrorCode::Truncated);
    QVERIFY(messageOf(c.error()).contains("binary data truncated: 1000 points need"));
    QVERIFY(c.error().byte_offset > 0);
  }

  void nonFinitePcdPoint() {
    writeText(root() / "nan.pcd",
              "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT "
              "1\nPOINTS 2\nDATA ascii\n1 2 3\nnan 2 3\n");
    auto c = io::readPcd((root() / "nan.pcd").string());
    QVERIFY(!c);
    QCOMPARE(c.error().code, ErrorCode::NonFinite);
    QVERIFY(messageOf(c.error()).contains("point 1 has a non-finite coordinate"));
    auto dropped = io::readPcd((root() / "nan.pcd").string(), true);
    QVERIFY(dropped);
    QCOMPARE(dropped->size(), size_t(1));
  }

  void scanWithoutPoseAndPoseWithoutScan() {
    const auto extra = makeSession(root(), "extra");
    io::writePcd((extra / "scans" / "555.500000.pcd").string(), square(5));
    auto s = io::loadSession(extra.string());
    QVERIFY(!s);
    QCOMPARE(s.error().code, ErrorCode::ScanPoseMismatch);
    QVERIFY(messageOf(s.error()).contains("555.500000.pcd: scan has no pose in poses.txt"));
    const auto missing = makeSession(root(), "missing");
    fs::remove(missing / "scans" / "100.100000.pcd");
    s = io::loadSession(missing.string());
    QVERIFY(!s);
    QVERIFY(messageOf(s.error()).contains("1 poses have no scan (first: line 2, t = 100.100000)"));
    writeText(missing / "session.json", R"({"allow_missing_scans": true})");
    s = io::loadSession(missing.string());
    QVERIFY(s);
    QCOMPARE(s->scanCount(), size_t(2));
    QVERIFY(!s->warnings.empty());
  }

  void indexNamedScans() {
    const fs::path folder = makeSession(root(), "indexed");
    fs::remove_all(folder / "scans");
    fs::create_directories(folder / "scans");
    for (int i = 0; i < 3; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.pcd", i);
      io::writePcd((folder / "scans" / name).string(), square(10 + i));
    }
    auto s = io::loadSession(folder.string());
    QVERIFY(s);
    QCOMPARE(io::loadScan(*s, 2)->size(), size_t(12));
  }

  void badNmeaChecksumsAreCountedAndSkipped() {
    writeText(root() / "rtk.nmea",
              "$GNZDA,003956.00,12,04,2019,00,00*7A\n"
              "$GNGGA,003956.00,4552.65403,S,17030.00668,E,4,12,0.64,14.2,M,1.8,M,,*51\n"
              "$GNGGA,003957.00,4552.65403,S,17030.00668,E,4,12,0.64,14.2,M,1.8,M,,*00\n"
              "$GNGST,003956.00,1,,,,0.02,0.02,0.03*46\n");
    QVERIFY(io::nmeaChecksumOk(
        "$GNGGA,003956.00,4552.65403,S,17030.00668,E,1,12,0.64,14.2,M,1.8,M,,*56"));
    auto r = io::readNmea((root() / "rtk.nmea").string());
    QVERIFY(r);
    QVERIFY(r->bad_checksums >= 1);
    bool reported = false;
    for (const auto& w : r->warnings)
      reported |= w.find("sentences with a bad checksum skipped") != std::string::npos;
    QVERIFY(reported);
  }

  void rtkWithNoFixRunsLidarOnly() {
    const auto folder = makeSession(root(), "nofix");
    writeText(folder / "rtk.csv",
              "t,lat,lon,alt,sigma_h,sigma_v,fix\n1,22.5,113.9,40,0.02,0.03,0\n2,nan,113.9,40,0.02,"
              "0.03,4\n");
    auto s = io::loadSession(folder.string());
    QVERIFY(s);
    QVERIFY(!s->hasRtk());
    bool lidar_only = false;
    for (const auto& w : s->warnings)
      lidar_only |= w.find("no RTK fix at all") != std::string::npos;
    QVERIFY(lidar_only);
  }

  void rtkCsvErrorsNameTheLine() {
    writeText(root() / "bad_rtk.csv",
              "t,lat,lon,alt,sigma_h,sigma_v,fix\n1,22.5,113.9,40,0.02,0.03,4\n2,north,113.9,40,0."
              "02,0.03,4\n");
    auto r = io::readRtkCsv((root() / "bad_rtk.csv").string());
    QVERIFY(!r);
    QVERIFY(messageOf(r.error()).contains("bad_rtk.csv:3: 'lat' value 'north' is not a number"));
    writeText(root() / "enu.csv", "t,e,n,u,sigma_h,sigma_v,fix\n1,10,20,3,0.02,0.03,4\n");
    r = io::readRtkCsv((root() / "enu.csv").string());
    QVERIFY(!r);
    QVERIFY(messageOf(r.error()).contains("enu_origin"));
    r = io::readRtkCsv((root() / "enu.csv").string(), io::Geodetic{22.5, 113.9, 40.0});
    QVERIFY(r);
    const io::EnuFrame frame({22.5, 113.9, 40.0});
    QVERIFY((frame.toEnu(r->samples[0].position) - Eigen::Vector3d(10, 20, 3)).norm() < 1e-6);
  }

  void sigmaFromFixTypeTableWhenNotReported() {
    writeText(root() / "nosigma.csv", "t,lat,lon,alt,fix\n1,22.5,113.9,40,5\n");
    auto r = io::readRtkCsv((root() / "nosigma.csv").string());
    QVERIFY(r);
    QCOMPARE(r->samples[0].sigma_h_m, 0.3);
    QCOMPARE(r->samples[0].sigma_v_m, 0.5);
    QVERIFY(!r->samples[0].sigma_reported);
  }

  void sessionNamesBecomeSafeFileNames() {
    QCOMPARE(io::safeFileName("flight-01"), std::string("flight-01"));
    QCOMPARE(io::safeFileName("../../etc/passwd"), std::string("_._.._etc_passwd"));
    QCOMPARE(io::safeFileName(".."), std::string("_."));
    QCOMPARE(io::safeFileName("a\tb\nc"), std::string("a_b_c"));
    QCOMPARE(io::safeFileName("Fl\xc3\xbcge"), std::string("Fl\xc3\xbcge"));  // UTF-8 kept
    QCOMPARE(io::safeFileName("bad\xff\xc3"), std::string("bad%FF%C3"));      // not UTF-8
    QCOMPARE(io::safeFileName(""), std::string("session"));
  }

  void sessionSetRefusesTwinsAndRenamesClashes() {
    auto a = io::loadSession(makeSession(root(), "twin-a").string());
    auto b = io::loadSession(makeSession(root(), "twin-b").string());
    QVERIFY(a && b);
    a->info.id = 1, b->info.id = 2;
    a->info.name = b->info.name = "flight/01";
    std::vector<io::Session> set{*a, *b};
    std::vector<std::string> warnings;
    QVERIFY(io::checkSessionSet(set, warnings));
    QCOMPARE(set[0].info.name, std::string("flight/01-1"));
    QCOMPARE(set[1].info.name, std::string("flight/01-2"));
    QCOMPARE(warnings.size(), size_t(2));
    set = {*a, *a};
    set[1].info.id = 3;
    auto twice = io::checkSessionSet(set, warnings);
    QVERIFY(!twice);
    QVERIFY(messageOf(twice.error()).contains("this session folder is listed twice"));
    set = {*a, *b};
    set[1].info.id = 1;
    auto same_id = io::checkSessionSet(set, warnings);
    QVERIFY(!same_id);
    QVERIFY(messageOf(same_id.error()).contains("session id 1 is also used by"));
  }

  void badSessionJson() {
    const auto folder = makeSession(root(), "json");
    writeText(folder / "session.json", R"({"scan_frame": "world"})");
    auto s = io::loadSession(folder.string());
    QVERIFY(!s);
    QVERIFY(
        messageOf(s.error()).contains("session.json: scan_frame: must be \"body\" or \"odom\""));
    writeText(folder / "session.json", "{ not json");
    s = io::loadSession(folder.string());
    QVERIFY(messageOf(s.error()).contains("invalid JSON"));
  }

  void fastLivo2WorldFrameScansBecomeBodyFrame() {
    const fs::path folder = root() / "livo";
    writeText(folder / "Log" / "pcd" / "lidar_poses.txt",
              "10.000000 5 0 0 0 0 0.7071068 0.7071068\n");
    PointCloud world;
    world.points = {{5.f, 1.f, 0.f}};  // 1 m ahead along the body x axis (rotated to +y)
    io::writePcd((folder / "Log" / "pcd" / "10.000000.pcd").string(), world);
    auto s = io::loadSession(folder.string());
    QVERIFY(s);
    QCOMPARE(s->layout, io::SessionLayout::FastLivo2Log);
    auto scan = io::loadScan(*s, 0);
    QVERIFY(scan);
    QVERIFY((scan->points[0] - Eigen::Vector3f(1, 0, 0)).norm() < 1e-4f);
  }

  void lammLayout() {
    const fs::path folder = root() / "lamm";
    writeText(folder / "00.txt", "1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n");
    QVERIFY(!io::writePcd((folder / "00" / "0.pcd").string(), square(3)));  // no folder yet
    fs::create_directories(folder / "00");
    io::writePcd((folder / "00" / "0.pcd").string(), square(3));
    io::writePcd((folder / "00" / "1.pcd").string(), square(4));
    auto s = io::loadSession(folder.string());
    QVERIFY2(s, s ? "" : s.error().describe().c_str());
    QCOMPARE(s->layout, io::SessionLayout::Lamm);
    QCOMPARE(io::loadScan(*s, 1)->size(), size_t(4));
  }

  void emptyScanRoundTrips() {
    const auto path = (root() / "empty.pcd").string();
    QVERIFY(io::writePcd(path, PointCloud{}));
    auto back = io::readPcd(path);
    QVERIFY2(back, back ? "" : back.error().describe().c_str());
    QCOMPARE(back->size(), size_t(0));
  }

  void roundTrips() {
    Trajectory t;
    for (int i = 0; i < 5; ++i)
      t.push_back({1712345678.1 + i * 0.1,
                   makePose({i * 1.5, -2.0, 100.25}, Eigen::Quaterniond(Eigen::AngleAxisd(
                                                         0.3 * i, Eigen::Vector3d::UnitZ())))});
    const auto path = (root() / "rt.txt").string();
    QVERIFY(io::writeTum(path, t));
    auto back = io::readTum(path);
    QVERIFY(back);
    for (size_t i = 0; i < t.size(); ++i) {
      QVERIFY(std::abs((*back)[i].t_s - t[i].t_s) < 1e-6);
      QVERIFY((*back)[i].T_world_body.isApprox(t[i].T_world_body, 1e-7));
    }
    for (auto encoding :
         {io::PcdEncoding::Ascii, io::PcdEncoding::Binary, io::PcdEncoding::BinaryCompressed}) {
      const auto pcd = (root() / ("rt" + std::to_string(int(encoding)) + ".pcd")).string();
      const PointCloud c = square(777);
      QVERIFY(io::writePcd(pcd, c, encoding));
      auto r = io::readPcd(pcd);
      QVERIFY(r);
      QCOMPARE(r->size(), c.size());
      QVERIFY((r->points[500] - c.points[500]).norm() < 1e-4f);
      QCOMPARE(r->intensity[500], c.intensity[500]);
    }
  }
};

QTEST_APPLESS_MAIN(TestImport)
#include "test_import.moc"
