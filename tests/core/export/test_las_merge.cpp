// Map parts on a ground grid and their merge: every point lands in exactly one part, and the
// merged file holds every part's records with the counts and bounds of all.
#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "export/las.h"
#include "export/las_merge.h"
#include "export/las_tiles.h"
#include "export/map_export.h"
#include "support/copc_validator.h"

using namespace umf;
using namespace umf::exporter;

namespace {

LasPoint pointAt(double x, double y, double z, uint16_t source) {
  LasPoint p;
  p.xyz = {x, y, z};
  p.source_id = source;
  p.gps_time = 1000.0 + x;
  return p;
}

// Writes `points` with the layout every part of one map shares.
void writeLas(const std::string& path, const std::vector<LasPoint>& points) {
  LasOptions options;
  options.offset = {500000.0, 4000000.0, 0.0};
  options.wkt = "PROJCS[\"WGS 84 / UTM zone 50N\"]";
  auto writer = LasWriter::open(path, options);
  QVERIFY(writer.has_value());
  QVERIFY((*writer)->write(points).has_value());
  QVERIFY((*writer)->close().has_value());
}

}  // namespace

class TestLasMerge : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

  std::string path(const char* name) {
    return dir_.filePath(QString::fromLatin1(name)).toStdString();
  }

 private Q_SLOTS:
  void everyPointIsInExactlyOnePart() {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> across(-5000.0, 5000.0);
    for (int parts : {1, 2, 3, 7}) {
      std::vector<int> per_part(size_t(parts), 0);
      for (int n = 0; n < 20000; ++n) {
        const Eigen::Vector3d p(across(random), across(random), 0.0);
        int owners = 0;
        for (int k = 0; k < parts; ++k) {
          const GroundTiles tiles{100.0, k, parts};
          if (tiles.contains(p)) ++owners, ++per_part[size_t(k)];
        }
        QCOMPARE(owners, 1);
      }
      // Spread: no part gets much less than its share of a 100 x 100 cell survey.
      for (int count : per_part)
        QVERIFY2(count > 20000 / parts / 2, qPrintable(QString::number(count)));
    }
  }

  void theMergeHoldsEveryPartsRecords() {
    const std::vector<LasPoint> a = {pointAt(500010.0, 4000020.0, 5.0, 1),
                                     pointAt(500011.5, 4000021.0, 6.0, 2)};
    const std::vector<LasPoint> b = {pointAt(499990.25, 4000030.0, -2.0, 3)};
    writeLas(path("a.las"), a);
    writeLas(path("empty.las"), {});
    writeLas(path("b.las"), b);
    auto merged = mergeLas({path("a.las"), path("empty.las"), path("b.las")}, path("map.las"));
    QVERIFY2(merged.has_value(), merged ? "" : merged.error().describe().c_str());
    QCOMPARE(merged->points, uint64_t(3));
    QCOMPARE(merged->points_per_input, (std::vector<uint64_t>{2, 0, 1}));
    auto read = readLas(path("map.las"));
    QVERIFY2(read.has_value(), read ? "" : read.error().describe().c_str());
    QCOMPARE(read->header.point_count, uint64_t(3));
    QCOMPARE(read->points.size(), size_t(3));
    QCOMPARE(read->points[2].source_id, uint16_t(3));
    QVERIFY(std::abs(read->points[2].xyz.x() - 499990.25) < 1e-3);
    // Bounds over the parts with points (the empty one's zeros do not count).
    QVERIFY(std::abs(read->header.min.x() - 499990.25) < 1e-3);
    QVERIFY(std::abs(read->header.max.x() - 500011.5) < 1e-3);
    QVERIFY(std::abs(read->header.min.z() + 2.0) < 1e-3);
    QVERIFY(std::abs(read->header.max.z() - 6.0) < 1e-3);
    QVERIFY(read->header.wkt.find("UTM zone 50N") != std::string::npos);
  }

  // A tile set: every record of every part in exactly one tile of the grid, each tile a LAS 1.4
  // file whose header counts and bounds are its own, and the index saying so.
  void aTileSetHoldsEveryRecordOnce() {
    std::mt19937 random(11);
    std::uniform_real_distribution<double> x(499700.0, 500450.0), y(3999800.0, 4000300.0),
        z(-5.0, 40.0);
    std::vector<LasPoint> a, b;
    for (int n = 0; n < 6000; ++n)
      (n % 3 ? a : b).push_back(pointAt(x(random), y(random), z(random), uint16_t(1 + n % 4)));
    writeLas(path("ta.las"), a);
    writeLas(path("tb.las"), b);
    const std::string folder = path("tiles");
    auto set = writeLasTileSet({path("ta.las"), path("tb.las")}, folder, 250.0);
    QVERIFY2(set.has_value(), set ? "" : set.error().describe().c_str());
    QCOMPARE(set->points, uint64_t(6000));
    // x spans cells 1998..2001 (4) and y 15999..16001 (3) of 250 m.
    QCOMPARE(set->tiles.size(), size_t(12));
    uint64_t sum = 0;
    std::map<uint16_t, uint64_t> per_source;
    for (const auto& tile : set->tiles) {
      auto read = readLas(folder + "/" + tile.file);
      QVERIFY2(read.has_value(), read ? "" : read.error().describe().c_str());
      QCOMPARE(read->header.point_count, tile.points);
      QCOMPARE(read->points.size(), size_t(tile.points));
      QVERIFY(read->header.wkt.find("UTM zone 50N") != std::string::npos);
      for (const auto& p : read->points) {
        QVERIFY(p.xyz.x() >= double(tile.ix) * 250.0 && p.xyz.x() < double(tile.ix + 1) * 250.0);
        QVERIFY(p.xyz.y() >= double(tile.iy) * 250.0 && p.xyz.y() < double(tile.iy + 1) * 250.0);
        QVERIFY(p.xyz.x() >= read->header.min.x() - 1e-3 &&
                p.xyz.x() <= read->header.max.x() + 1e-3);
        ++per_source[p.source_id];
      }
      QVERIFY(std::abs(read->header.min.z() - tile.min[2]) < 1e-9);
      sum += tile.points;
    }
    QCOMPARE(sum, uint64_t(6000));
    for (uint16_t source = 1; source <= 4; ++source) QCOMPARE(per_source[source], uint64_t(1500));
    // A tile as an independent LAS 1.4 reader sees it: its own count, bounds and records.
    const auto& tile = set->tiles[4];
    auto read = readLas(folder + "/" + tile.file);
    QVERIFY(read.has_value() && !read->points.empty());
    const auto& last = read->points.back();
    const nlohmann::json expected = {{"point_count", tile.points},
                                     {"point_format", read->header.point_format},
                                     {"system_identifier", read->header.system_identifier},
                                     {"file_source_id", read->header.file_source_id},
                                     {"wkt_contains", "UTM zone 50N"},
                                     {"min", {tile.min[0], tile.min[1], tile.min[2]}},
                                     {"max", {tile.max[0], tile.max[1], tile.max[2]}},
                                     {"points",
                                      {{{"index", tile.points - 1},
                                        {"x", last.xyz.x()},
                                        {"y", last.xyz.y()},
                                        {"z", last.xyz.z()},
                                        {"source_id", last.source_id},
                                        {"gps_time", last.gps_time}}}}};
    test::validateWithCopc(folder + "/" + tile.file, expected);
    auto index = readLasTileIndex(folder);
    QVERIFY2(index.has_value(), index ? "" : index.error().describe().c_str());
    QCOMPARE(index->tiles.size(), set->tiles.size());
    QCOMPARE(index->tiles[5].points_per_source, set->tiles[5].points_per_source);
    QVERIFY(!QFile::exists(QString::fromStdString(folder + "/.records")));
    // An index naming a file outside its folder is refused.
    std::filesystem::create_directories(path("badtiles"));
    std::ofstream(path("badtiles") + "/index.json")
        << R"({"cell_m": 250, "points": 1, "tiles": [{"file": "../x.las", "cell": [0, 0],)"
        << R"( "min": [0, 0, 0], "max": [1, 1, 1], "points": 1, "points_per_source": {}}]})";
    QVERIFY(!readLasTileIndex(path("badtiles")).has_value());
  }

  void aPartOfAnotherLayoutOrTruncatedIsRefused() {
    writeLas(path("one.las"), {pointAt(500010.0, 4000020.0, 5.0, 1)});
    {
      LasOptions other;  // another offset: the records would mean other coordinates
      other.offset = {0.0, 0.0, 0.0};
      auto writer = LasWriter::open(path("other.las"), other);
      QVERIFY(writer.has_value());
      QVERIFY((*writer)->write(pointAt(10.0, 20.0, 5.0, 1)).has_value());
      QVERIFY((*writer)->close().has_value());
    }
    auto mixed = mergeLas({path("one.las"), path("other.las")}, path("mixed.las"));
    QVERIFY(!mixed.has_value());
    QVERIFY(mixed.error().describe().find("other.las") != std::string::npos);
    QVERIFY(!QFile::exists(QString::fromStdString(path("mixed.las"))));
    // Cut short: the size no longer matches the header's count.
    std::filesystem::copy_file(path("one.las"), path("cut.las"));
    std::filesystem::resize_file(path("cut.las"), std::filesystem::file_size(path("cut.las")) - 3);
    auto cut = mergeLas({path("one.las"), path("cut.las")}, path("cut-merged.las"));
    QVERIFY(!cut.has_value());
    QVERIFY(cut.error().describe().find("cut.las") != std::string::npos);
    QVERIFY(!mergeLas({}, path("none.las")).has_value());
    QVERIFY(!mergeLas({path("missing.las")}, path("none.las")).has_value());
  }
};

QTEST_APPLESS_MAIN(TestLasMerge)
#include "test_las_merge.moc"
