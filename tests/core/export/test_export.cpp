#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <span>

#include "export/crs_converter.h"
#include "export/las.h"
#include "export/map_export.h"
#include "export/ply.h"
#include "export/trajectory_export.h"
#include "io/geo.h"
#include "io/pcd.h"
#include "io/ply_reader.h"
#include "io/session.h"
#include "io/tum.h"
#include "sim/survey.h"
#include "support/copc_validator.h"

using namespace umf;
using namespace umf::exporter;

class TestExport : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  std::string dir() const { return tmp_.path().toStdString(); }
  std::string real_ = std::string(UMF_SHARED_DIR) + "/data/real/";

 private Q_SLOTS:
  void lasRoundTripThroughOurReader() {
    LasOptions options;
    options.offset = {500000.0, 2490000.0, 10.0};
    options.wkt = io::UtmZone{50, true}.wkt();
    options.residual_extra_bytes = true;
    auto writer = LasWriter::open(dir() + "/rt.las", options);
    QVERIFY(writer);
    std::vector<LasPoint> points(100);
    for (int i = 0; i < 100; ++i) {
      auto& p = points[size_t(i)];
      p.xyz = {500000.0 + i * 1.2345, 2490000.0 + i * 0.5, 10.0 + 0.01 * i};
      p.intensity = uint16_t(i * 100), p.red = uint16_t(i * 600), p.source_id = uint16_t(1 + i % 3);
      p.gps_time = 4.2e8 + i * 0.1, p.overlap = i % 2, p.residual = 0.001f * i;
    }
    QVERIFY((*writer)->write(points));
    QVERIFY((*writer)->close());
    auto back = readLas(dir() + "/rt.las");
    QVERIFY2(back, back ? "" : back.error().describe().c_str());
    QCOMPARE(back->header.version_minor, 4);
    QCOMPARE(back->header.point_format, 7);
    QCOMPARE(back->header.record_length, 40);  // 36 + the float residual extra byte
    QCOMPARE(back->header.point_count, uint64_t(100));
    QCOMPARE(back->header.global_encoding, uint16_t(0x11));
    QCOMPARE(back->header.system_identifier, std::string("MERGE"));
    QVERIFY(back->header.wkt.find("UTM zone 50N") != std::string::npos);
    QVERIFY(std::abs(back->header.max.x() - points.back().xyz.x()) < 0.0006);
    for (size_t i = 0; i < points.size(); ++i) {
      QVERIFY((back->points[i].xyz - points[i].xyz).cwiseAbs().maxCoeff() <= 0.0005 + 1e-9);
      QCOMPARE(back->points[i].source_id, points[i].source_id);
      QCOMPARE(back->points[i].gps_time, points[i].gps_time);
      QCOMPARE(back->points[i].red, points[i].red);
      QCOMPARE(back->points[i].overlap, points[i].overlap);
    }
  }

  // Chunks encoded apart (the export's threads) and appended in order: a bad point is named by
  // its number in the file, and the points before it are written.
  void lasChunksNameABadPointByItsPlaceInTheFile() {
    auto writer = LasWriter::open(dir() + "/chunks.las", {});
    QVERIFY(writer);
    std::vector<LasPoint> first(3), second(4);
    for (size_t i = 0; i < first.size(); ++i) first[i].xyz = {double(i), 1.0, 2.0};
    for (size_t i = 0; i < second.size(); ++i) second[i].xyz = {10.0 + double(i), 1.0, 2.0};
    second[2].xyz.y() = NAN;
    const LasChunk a = (*writer)->encodeChunk(first), b = (*writer)->encodeChunk(second);
    QVERIFY(!a.error && b.error);
    QCOMPARE(b.count, uint64_t(2));
    QVERIFY((*writer)->append(a));
    const auto failed = (*writer)->append(b);
    QVERIFY(!failed);
    QCOMPARE(failed.error().code, ErrorCode::NonFinite);
    QCOMPARE(QString::fromStdString(failed.error().message), QString("point 5 is not finite"));
    QCOMPARE((*writer)->count(), uint64_t(5));
    QVERIFY((*writer)->close());
    const auto back = readLas(dir() + "/chunks.las");
    QVERIFY(back);
    QCOMPARE(back->points.size(), size_t(5));
    QCOMPARE(back->header.max.x(), 11.0);
  }

  void lasRejectsNonFiniteAndOutOfRange() {
    auto writer = LasWriter::open(dir() + "/bad.las", {});
    QVERIFY(writer);
    LasPoint p;
    p.xyz = {NAN, 0, 0};
    QCOMPARE((*writer)->write(p).error().code, ErrorCode::NonFinite);
    p.xyz = {1e8, 0, 0};
    QVERIFY(QString::fromStdString((*writer)->write(p).error().message).contains("int32 range"));
    QVERIFY(!LasWriter::open("/nonexistent-dir/x.las", {}));
  }

  void batchesWriteTheSameBytesAsSinglePointsAndStopAtABadOne() {
    std::vector<LasPoint> points(300);
    for (size_t i = 0; i < points.size(); ++i)
      points[i].xyz = {0.25 * double(i), -1.5 * double(i), 3.0}, points[i].gps_time = double(i);
    auto one = LasWriter::open(dir() + "/one.las", {});
    auto batch = LasWriter::open(dir() + "/batch.las", {});
    QVERIFY(one && batch);
    for (const auto& p : points) QVERIFY((*one)->write(p));
    QVERIFY((*batch)->write(std::span<const LasPoint>(points).first(100)));
    QVERIFY((*batch)->write(std::span<const LasPoint>(points).subspan(100)));
    QVERIFY((*one)->close() && (*batch)->close());
    auto bytes = [](const std::string& path) {
      std::ifstream in(path, std::ios::binary);
      std::string b((std::istreambuf_iterator<char>(in)), {});
      return b.size() > 110 ? b.substr(0, 90) + b.substr(94) : b;  // without the creation date
    };
    QCOMPARE(bytes(dir() + "/batch.las"), bytes(dir() + "/one.las"));
    // A non-finite point in a batch: the points before it are in the file, the error names it.
    auto bad = LasWriter::open(dir() + "/bad-batch.las", {});
    QVERIFY(bad);
    points[150].xyz.x() = NAN;
    const auto error = (*bad)->write(points);
    QVERIFY(!error);
    QVERIFY(QString::fromStdString(error.error().message).contains("point 150"));
    QVERIFY((*bad)->close());
    QCOMPARE(readLas(dir() + "/bad-batch.las")->header.point_count, uint64_t(150));

    std::vector<PlyPoint> vertices;
    for (int i = 0; i < 500; ++i)
      vertices.push_back({{i * 0.5, 2.0, -i * 0.25}, 0x0a0b0cu, 0.5f * i});
    auto ply = PlyWriter::open(dir() + "/batch.ply", PlyOptions{});
    QVERIFY(ply && (*ply)->write(vertices) && (*ply)->write(std::span(vertices).first(10)));
    QVERIFY((*ply)->close());
    auto back = io::readPly(dir() + "/batch.ply");
    QVERIFY(back);
    QCOMPARE(back->xyz.size(), size_t(510));
    QCOMPARE(back->xyz[499], Eigen::Vector3d(249.5, 2.0, -124.75));
    QCOMPARE(back->rgb[3], 0x0a0b0cu);
    QCOMPARE(back->intensity[505], 2.5f);
  }

  void gpsTimeIsAdjustedStandard() {
    // 2024-04-05 19:14:38 UTC = GPS week 2308; adjusted GPS = GPS seconds − 1e9.
    QCOMPARE(unixToAdjustedGps(1712344478.0), 1712344478.0 - 315964800.0 + 18.0 - 1e9);
  }

  // One scan taken at a known UTC instant, its RTK log written in each time base the receivers
  // use: the LAS point time must be that instant in GPS terms, to 1 ms, or GPS week time when
  // the week cannot be known, never a wrong adjusted standard time.
  void lasTimeForEveryTimeBase_data() {
    QTest::addColumn<QString>("declared");  // session.json; "" = detected
    QTest::addColumn<int>("week");
    QTest::addColumn<QString>("date");
    QTest::addColumn<QString>("clock");   // what the RTK log counts
    QTest::addColumn<QString>("expect");  // adjusted | week | none
    QTest::newRow("unix utc") << "unix_utc" << -1 << ""
                              << "unix"
                              << "adjusted";
    QTest::newRow("unix utc, detected") << "" << -1 << ""
                                        << "unix"
                                        << "adjusted";
    QTest::newRow("gps seconds") << "gps" << -1 << ""
                                 << "gps"
                                 << "adjusted";
    QTest::newRow("gps week + seconds") << "gps_week" << 2395 << ""
                                        << "sow"
                                        << "adjusted";
    QTest::newRow("gps seconds of week") << "gps_week" << -1 << ""
                                         << "sow"
                                         << "week";
    QTest::newRow("seconds of week, detected") << "" << -1 << ""
                                               << "sow"
                                               << "week";
    QTest::newRow("utc day + date") << "utc_day" << -1 << "2025-12-06"
                                    << "sod"
                                    << "adjusted";
    QTest::newRow("utc day, no date") << "utc_day" << -1 << ""
                                      << "sod"
                                      << "none";
  }
  void lasTimeForEveryTimeBase() {
    QFETCH(QString, declared);
    QFETCH(int, week);
    QFETCH(QString, date);
    QFETCH(QString, clock);
    QFETCH(QString, expect);
    // Truth: 2025-12-06 05:46:40.25 UTC = GPS week 2395, 539218.25 s (GPS - UTC = 18 s).
    const double unix_truth = 1765000000.25, gps_truth = unix_truth - 315964800.0 + 18.0;
    const double sow_truth = gps_truth - 2395 * 604800.0, sod_truth = unix_truth - 1764979200.0;
    QCOMPARE(sow_truth, 539218.25);
    const double rtk_clock = clock == "unix"  ? unix_truth
                             : clock == "gps" ? gps_truth
                             : clock == "sow" ? sow_truth
                                              : sod_truth;
    const double t_odometry = 5000.25;  // the LiDAR's own clock
    const std::string folder = dir() + "/timebase-" + std::string(QTest::currentDataTag());
    std::filesystem::create_directories(folder + "/scans");
    {
      std::ofstream(folder + "/poses.txt") << "5000.25 0 0 0 0 0 0 1\n";
      std::ofstream rtk(folder + "/rtk.csv");
      rtk << "t,lat,lon,alt,sigma_h,sigma_v,fix\n";
      for (int k = -1; k <= 1; ++k)
        rtk << std::fixed << std::setprecision(3) << rtk_clock + k
            << ",22.3,114.2,50,0.02,0.03,4\n";
      nlohmann::json info = {{"name", "f"}};
      if (!declared.isEmpty()) info["rtk_time_base"] = declared.toStdString();
      if (week >= 0) info["gps_week"] = week;
      if (!date.isEmpty()) info["rtk_date"] = date.toStdString();
      std::ofstream(folder + "/session.json") << info.dump();
    }
    PointCloud scan;
    for (int i = 0; i < 5; ++i) scan.points.emplace_back(5.0f + i, 1.0f, 0.0f);
    QVERIFY(io::writePcd(folder + "/scans/0.pcd", scan));
    auto session = io::loadSession(folder);
    QVERIFY2(session, session ? "" : session.error().describe().c_str());
    SessionMapInput in;
    in.session = &*session;
    in.poses_enu = session->poses;
    in.time_offset_s = t_odometry - rtk_clock;  // t_rtk + offset = t_odometry
    MapExportOptions options;
    options.crs = CrsChoice::LocalEnu;
    options.write_ply = false;
    auto result = exportMap({in}, io::EnuFrame({22.3, 114.2, 50}), options, folder + "/map");
    QVERIFY2(result, result ? "" : result.error().describe().c_str());
    auto las = readLas(folder + "/map.las");
    QVERIFY(las);
    QCOMPARE(las->points.size(), size_t(5));
    const bool adjusted_bit = las->header.global_encoding & 1;
    QCOMPARE(adjusted_bit, expect == "adjusted");
    const double wanted = expect == "adjusted" ? gps_truth - 1e9
                          : expect == "week"   ? sow_truth
                                               : 0.0;
    for (const auto& p : las->points)
      QVERIFY2(std::abs(p.gps_time - wanted) < 1e-3,
               qPrintable(QString("%1 vs %2").arg(p.gps_time, 0, 'f', 4).arg(wanted, 0, 'f', 4)));
    if (expect != "adjusted") QVERIFY(!result->time_warnings.empty());
  }

  void realLasFilesReadAndAgree() {
    if (!std::filesystem::exists(real_)) QSKIP("shared real data absent");
    auto las14 = readLas(real_ + "pdal/las/autzen_trim_7.las");
    QVERIFY2(las14, las14 ? "" : las14.error().describe().c_str());
    QCOMPARE(las14->header.point_format, 7);
    QCOMPARE(las14->points.size(), size_t(110000));
    auto las12 = readLas(real_ + "pdal/las/autzen_trim.las");
    QVERIFY(las12);
    QCOMPARE(las12->header.point_format, 3);
    QCOMPARE(las12->points.size(), size_t(110000));
    for (size_t i = 0; i < 110000; i += 997) {
      QVERIFY((las14->points[i].xyz - las12->points[i].xyz).norm() < 0.011);
      QCOMPARE(las14->points[i].gps_time, las12->points[i].gps_time);
    }
    auto laz = readLas(real_ + "pdal/laz/autzen_trim.laz");
    QVERIFY(!laz);
    QVERIFY(QString::fromStdString(laz.error().message).contains("LAZ"));
    auto strips = readLas(real_ + "pdal/autzen/autzen-thin.las");
    QVERIFY(strips);
    std::set<uint16_t> sources;
    for (const auto& p : strips->points) sources.insert(p.source_id);
    QCOMPARE(sources.size(), size_t(9));  // flight strips 7326–7334
  }

  void demoExportPassesTheIndependentReaderAndPlyReadsBackInPcl() {
    auto sim = sim::simulateSurvey(*sim::preset("demo"),
                                   {.seed = 2, .sessions = 2, .write_reference_map = false},
                                   dir() + "/demo");
    QVERIFY2(sim, sim ? "" : sim.error().describe().c_str());
    std::vector<io::Session> sessions;
    std::vector<SessionMapInput> inputs;
    for (const auto& s : sim->sessions) sessions.push_back(*io::loadSession(s.folder));
    std::ifstream truth_file(sessions[0].folder + "/ground_truth/truth.json");
    const auto truth = nlohmann::json::parse(truth_file);
    const io::Geodetic origin{truth["enu_origin"][0], truth["enu_origin"][1],
                              truth["enu_origin"][2]};
    for (const auto& s : sessions) {
      std::ifstream tf(s.folder + "/ground_truth/truth.json");
      SessionMapInput in;
      in.session = &s;
      in.poses_enu = *io::readTum(s.folder + "/ground_truth/poses.txt");
      in.time_offset_s = nlohmann::json::parse(tf)["rtk_time_offset_s"];
      inputs.push_back(std::move(in));
    }
    MapExportOptions options;
    options.scan_stride = 10;
    const io::EnuFrame frame(origin);
    auto result = exportMap(inputs, frame, options, dir() + "/map");
    QVERIFY2(result, result ? "" : result.error().describe().c_str());
    QVERIFY(result->points > 100000);

    // Expected values computed independently of the writer: scan 0 of session 1 placed with its
    // true pose, converted to UTM by GeographicLib, first returns beyond the 1 m minimum range.
    const io::UtmZone zone = io::utmZoneOf(origin);
    auto scan = io::loadScan(sessions[0], 0);
    nlohmann::json expected;
    expected["point_count"] = result->points;
    expected["point_format"] = 7;
    expected["system_identifier"] = "MERGE";
    expected["file_source_id"] = 0;
    expected["wkt_contains"] = "UTM zone " + std::to_string(zone.zone) + (zone.north ? "N" : "S");
    const double gps0 = unixToAdjustedGps(inputs[0].poses_enu[0].t_s - inputs[0].time_offset_s);
    int index = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (size_t k = 0; k < scan->size() && index < 20; ++k) {
      if (scan->points[k].norm() < 1.0f) continue;
      const Eigen::Vector3d utm = io::toUtm(
          frame.toGeodetic(inputs[0].poses_enu[0].T_world_body * scan->points[k].cast<double>()),
          zone);
      expected["points"].push_back({{"index", index},
                                    {"x", utm.x()},
                                    {"y", utm.y()},
                                    {"z", utm.z()},
                                    {"source_id", 1},
                                    {"gps_time", gps0},
                                    {"red", 0}});
      ++index;
    }
    // Bounds from our own PLY (read by PCL), which must agree with the LAS header.
    auto ply = io::readPly(dir() + "/map.ply");
    QVERIFY2(ply, ply ? "" : ply.error().describe().c_str());
    QCOMPARE(uint64_t(ply->xyz.size()), result->points);
    for (const auto& p : ply->xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    expected["min"] = {lo.x(), lo.y(), lo.z()};
    expected["max"] = {hi.x(), hi.y(), hi.z()};
    // The exporter converts each scan through a quadratic fitted to GeographicLib; every
    // point of scan 0 must lie within a tenth of the LAS millimetre of the exact conversion.
    double worst_m = 0.0;
    size_t at = 0;
    for (size_t k = 0; k < scan->size(); ++k) {
      if (scan->points[k].norm() < 1.0f) continue;
      const Eigen::Vector3d exact = io::toUtm(
          frame.toGeodetic(inputs[0].poses_enu[0].T_world_body * scan->points[k].cast<double>()),
          zone);
      worst_m = std::max(worst_m, (ply->xyz[at++] - exact).cwiseAbs().maxCoeff());
    }
    qInfo("scan 0: %zu points, largest deviation from GeographicLib %.2e m", at, worst_m);
    QVERIFY(at > 1000);
    QVERIFY(worst_m < 1e-4);
    // The last point is session 2's: its source id.
    expected["points"].push_back(
        {{"index", result->points - 1},
         {"x", ply->xyz.back().x()},
         {"y", ply->xyz.back().y()},
         {"z", ply->xyz.back().z()},
         {"source_id", 2},
         {"gps_time",
          unixToAdjustedGps(inputs[1].poses_enu[(inputs[1].poses_enu.size() - 1) / 10 * 10].t_s -
                            inputs[1].time_offset_s)}});
    test::validateWithCopc(dir() + "/map.las", expected);
  }

  // A scan-sized box is converted through its fitted quadratic within the tolerance; a box
  // kilometres wide fails the check and is converted point by point, exactly.
  void crsConverterFitsScansAndFallsBackOnWideOnes() {
    const io::EnuFrame frame(io::Geodetic{47.3, 8.5, 420.0});
    const CrsConverter crs(frame, CrsChoice::Utm);
    std::mt19937 rng(3);
    auto scan = [&](double extent_m) {
      std::uniform_real_distribution<double> u(-extent_m, extent_m), h(-30.0, 60.0);
      std::vector<Eigen::Vector3d> points;
      for (int i = 0; i < 4000; ++i) points.push_back({300.0 + u(rng), -200.0 + u(rng), h(rng)});
      return points;
    };
    auto worstError = [&](const std::vector<Eigen::Vector3d>& enu) {
      auto converted = enu;
      crs.convert(converted);
      double worst = 0.0;
      for (size_t i = 0; i < enu.size(); ++i)
        worst = std::max(worst, (converted[i] - crs(enu[i])).cwiseAbs().maxCoeff());
      return worst;
    };
    const double scan_error = worstError(scan(150.0));
    QCOMPARE(crs.exactScans(), size_t(0));
    QVERIFY2(scan_error < CrsConverter::kFitTolerance, qPrintable(QString::number(scan_error)));
    const double wide_error = worstError(scan(40000.0));
    QCOMPARE(crs.exactScans(), size_t(1));
    QCOMPARE(wide_error, 0.0);
    qInfo("300 m scan: %.1e m from GeographicLib; an 80 km box is converted exactly", scan_error);
  }

  void plyWriterStreamsAndPatchesTheCount() {
    PlyOptions options;
    options.scalar_names = {"residual"};
    auto writer = PlyWriter::open(dir() + "/s.ply", options);
    QVERIFY(writer);
    for (int i = 0; i < 1234; ++i)
      QVERIFY((*writer)->write({i * 0.5, 1e6 + i, -3.25}, 0x102030u, float(i), {0.5f}));
    QVERIFY(!(*writer)->write({0, 0, 0}, 0, 0.f, {}));
    QVERIFY((*writer)->close());
    auto back = io::readPly(dir() + "/s.ply");
    QVERIFY2(back, back ? "" : back.error().describe().c_str());
    QCOMPARE(back->xyz.size(), size_t(1234));
    QCOMPARE(back->xyz[1000], Eigen::Vector3d(500.0, 1e6 + 1000, -3.25));
    QCOMPARE(back->rgb.size(), size_t(1234));
    QCOMPARE(back->intensity.size(), size_t(1234));
    QCOMPARE(back->rgb[5], 0x102030u);
    QCOMPARE(back->intensity[7], 7.f);
  }

  void trajectoriesAsTumAndCsv() {
    Trajectory t;
    for (int i = 0; i < 10; ++i)
      t.push_back(
          {1712345678.0 + i, makePose({i * 2.0, -1.0, 50.0}, Eigen::Quaterniond::Identity())});
    const io::EnuFrame frame({22.5, 113.9, 40.0});
    QVERIFY(exportTrajectory(t, frame, dir() + "/traj"));
    auto back = io::readTum(dir() + "/traj.txt");
    QVERIFY(back);
    QCOMPARE(back->size(), size_t(10));
    QVERIFY((*back)[9].T_world_body.isApprox(t[9].T_world_body, 1e-6));
    std::ifstream csv(dir() + "/traj.csv");
    std::string header, first;
    std::getline(csv, header);
    std::getline(csv, first);
    QCOMPARE(header, std::string("t,e,n,u,qx,qy,qz,qw,lat,lon,alt"));
    double values[11];
    QCOMPARE(std::sscanf(first.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &values[0],
                         &values[1], &values[2], &values[3], &values[4], &values[5], &values[6],
                         &values[7], &values[8], &values[9], &values[10]),
             11);
    const io::Geodetic g = frame.toGeodetic({0.0, -1.0, 50.0});
    QVERIFY(std::abs(values[8] - g.lat_deg) < 1e-9 && std::abs(values[10] - g.alt_m) < 1e-3);
  }

  void realPlyReads() {
    if (!std::filesystem::exists(real_)) QSKIP("shared real data absent");
    auto target = io::readPly(real_ + "small_gicp/target.ply");
    QVERIFY2(target, target ? "" : target.error().describe().c_str());
    QCOMPARE(target->xyz.size(), size_t(69088));
    QVERIFY(!target->intensity.empty());
  }
};

QTEST_GUILESS_MAIN(TestExport)
#include "test_export.moc"
