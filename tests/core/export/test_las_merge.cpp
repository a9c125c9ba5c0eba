// Map parts on a ground grid and their merge: every point lands in exactly one part, and the
// merged file holds every part's records with the counts and bounds of all.
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <random>

#include "export/las.h"
#include "export/las_merge.h"
#include "export/map_export.h"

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
