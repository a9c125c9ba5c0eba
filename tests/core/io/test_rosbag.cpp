#include <bzlib.h>
#include <lz4frame.h>

#include <QTemporaryDir>
#include <QtTest>
#include <cstring>
#include <fstream>

#include "io/rosbag.h"

using namespace umf;

namespace {

// A minimal ROS bag 2.0 writer for the test: connection records, message records and chunks
// compressed with none / bz2 / lz4, as rosbag writes them (index records are not needed to
// read sequentially, and the reader skips them).
class BagWriter {
 public:
  static std::string field(const std::string& name, const std::string& value) {
    std::string f = name + "=" + value;
    const uint32_t len = uint32_t(f.size());
    return std::string(reinterpret_cast<const char*>(&len), 4) + f;
  }
  template <class T>
  static std::string bin(T v) {
    return std::string(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  static std::string record(const std::string& header, const std::string& data) {
    return bin(uint32_t(header.size())) + header + bin(uint32_t(data.size())) + data;
  }
  static std::string connection(uint32_t id, const std::string& topic, const std::string& type) {
    return record(field("op", "\x07") + field("conn", bin(id)) + field("topic", topic),
                  field("topic", topic) + field("type", type) + field("md5sum", "0") +
                      field("message_definition", ""));
  }
  static std::string message(uint32_t conn, double t, const std::string& data) {
    const uint64_t time =
        uint64_t(uint32_t(t)) | (uint64_t(uint32_t(std::llround((t - std::floor(t)) * 1e9))) << 32);
    return record(field("op", "\x02") + field("conn", bin(conn)) + field("time", bin(time)), data);
  }
  static std::string navSatFix(double t, double lat, double lon, double alt, int8_t status) {
    std::string m = bin(uint32_t(0)) + bin(uint32_t(t)) +
                    bin(uint32_t(std::llround((t - std::floor(t)) * 1e9)));
    m += bin(uint32_t(3)) + "gps" + bin(status) + bin(uint16_t(1)) + bin(lat) + bin(lon) + bin(alt);
    for (int k = 0; k < 9; ++k) m += bin(0.0);
    return m + bin(uint8_t(0));  // COVARIANCE_TYPE_UNKNOWN, as DJI publishes
  }
  static std::string chunk(const std::string& kind, const std::string& inner) {
    std::string data = inner;
    if (kind == "bz2") {
      std::vector<char> out(inner.size() * 2 + 600);
      unsigned int len = unsigned(out.size());
      BZ2_bzBuffToBuffCompress(out.data(), &len, const_cast<char*>(inner.data()),
                               unsigned(inner.size()), 9, 0, 0);
      data.assign(out.data(), len);
    } else if (kind == "lz4") {
      std::vector<char> out(LZ4F_compressFrameBound(inner.size(), nullptr));
      const size_t len =
          LZ4F_compressFrame(out.data(), out.size(), inner.data(), inner.size(), nullptr);
      data.assign(out.data(), len);
    }
    return record(field("op", "\x05") + field("compression", kind) +
                      field("size", bin(uint32_t(inner.size()))),
                  data);
  }
};

std::string makeBag() {
  std::string bag = "#ROSBAG V2.0\n";
  bag += BagWriter::record(BagWriter::field("op", "\x03") +
                               BagWriter::field("index_pos", BagWriter::bin(uint64_t(0))) +
                               BagWriter::field("conn_count", BagWriter::bin(uint32_t(3))) +
                               BagWriter::field("chunk_count", BagWriter::bin(uint32_t(3))),
                           std::string(64, ' '));
  const char* kinds[3] = {"none", "bz2", "lz4"};
  for (int c = 0; c < 3; ++c) {
    std::string inner;
    if (c == 0) {
      inner += BagWriter::connection(0, "/dji_osdk_ros/rtk_position", "sensor_msgs/NavSatFix");
      inner += BagWriter::connection(1, "/dji_osdk_ros/rtk_info_position", "std_msgs/UInt8");
      inner += BagWriter::connection(2, "/dji_osdk_ros/gps_position", "sensor_msgs/NavSatFix");
    }
    for (int k = 0; k < 10; ++k) {
      const double t = 1700000000.0 + c * 2.0 + k * 0.2;
      const int solution = c == 0 ? 50 : (c == 1 ? 34 : 16);
      inner += BagWriter::message(1, t - 0.01, std::string(1, char(solution)));
      inner +=
          BagWriter::message(0, t, BagWriter::navSatFix(t, 22.5 + k * 1e-6, 113.9, 40.0 + c, 2));
      inner += BagWriter::message(2, t, BagWriter::navSatFix(t, 0.0, 0.0, 0.0, 0));
    }
    bag += BagWriter::chunk(kinds[c], inner);
  }
  return bag;
}

}  // namespace

class TestRosbag : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private Q_SLOTS:
  void readsDjiRtkFromAllChunkKinds() {
    const std::string path = tmp_.filePath("rtk.bag").toStdString();
    std::ofstream(path, std::ios::binary) << makeBag();
    io::RosbagRtkOptions options;
    options.altitude_is_msl = true;
    options.geoid_separation_m = -3.5;
    auto r = io::readRosbagRtk(path, options);
    QVERIFY2(r, r ? "" : r.error().describe().c_str());
    QCOMPARE(r->chunks, size_t(3));
    QCOMPARE(r->fix_topic, std::string("/dji_osdk_ros/rtk_position"));
    QCOMPARE(r->solution_topic, std::string("/dji_osdk_ros/rtk_info_position"));
    QCOMPARE(r->rtk.samples.size(), size_t(30));
    const auto& first = r->rtk.samples.front();
    QCOMPARE(first.t_s, 1700000000.0);
    QCOMPARE(first.position.alt_m, 40.0 - 3.5);
    QCOMPARE(first.fix, io::FixType::RtkFixed);
    QCOMPARE(first.sigma_h_m, 0.02);
    QVERIFY(!first.sigma_reported);
    QCOMPARE(r->rtk.samples[15].fix, io::FixType::RtkFloat);  // bz2 chunk, solution 34
    QCOMPARE(r->rtk.samples[15].sigma_h_m, 0.3);
    QCOMPARE(r->rtk.samples[25].fix, io::FixType::Single);  // lz4 chunk, solution 16
    QCOMPARE(r->rtk.samples[25].position.lat_deg, 22.5 + 5e-6);
  }

  void truncatedAndForeignFilesAreClearErrors() {
    const std::string bag = makeBag();
    const std::string cut = tmp_.filePath("cut.bag").toStdString();
    std::ofstream(cut, std::ios::binary) << bag.substr(0, bag.size() - 40);
    auto r = io::readRosbagRtk(cut);
    QVERIFY(!r);
    QCOMPARE(r.error().code, ErrorCode::Truncated);
    QVERIFY(r.error().byte_offset > 13);
    const std::string other = tmp_.filePath("other.bag").toStdString();
    std::ofstream(other) << "#ROSBAG V1.2\n";
    r = io::readRosbagRtk(other);
    QVERIFY(!r);
    QVERIFY(QString::fromStdString(r.error().describe()).contains("not a ROS bag 2.0"));
  }

  void djiSolutionCodes() {
    QCOMPARE(io::fixFromDjiSolution(50), io::FixType::RtkFixed);
    QCOMPARE(io::fixFromDjiSolution(17), io::FixType::RtkFloat);
    QCOMPARE(io::fixFromDjiSolution(48), io::FixType::RtkFloat);
    QCOMPARE(io::fixFromDjiSolution(16), io::FixType::Single);
    QCOMPARE(io::fixFromDjiSolution(0), io::FixType::Invalid);
  }
};

QTEST_APPLESS_MAIN(TestRosbag)
#include "test_rosbag.moc"
