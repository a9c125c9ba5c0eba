#include <QtTest>

#include "common/point_cloud.h"
#include "common/pose.h"
#include "common/progress.h"

using namespace umf;

class TestPointCloud : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void appendFillsMissingAttributes() {
    PointCloud a;
    a.points = {{0, 0, 0}, {1, 0, 0}};
    PointCloud b;
    b.points = {{2, 0, 0}};
    b.intensity = {7.f};
    a.append(b);
    QCOMPARE(a.size(), size_t(3));
    QVERIFY(a.consistent());
    QCOMPARE(a.intensity.size(), size_t(3));
    QCOMPARE(a.intensity[0], 0.f);
    QCOMPARE(a.intensity[2], 7.f);
    QVERIFY(!a.hasRgb());
  }
  void inconsistentAttributeIsDetected() {
    PointCloud a;
    a.points = {{0, 0, 0}, {1, 0, 0}};
    a.rgb = {1};
    QVERIFY(!a.consistent());
  }
  void boundsCoverEveryPoint() {
    PointCloud a;
    a.points = {{-1, 2, 3}, {4, -5, 6}, {0, 0, -7}};
    Eigen::Vector3f lo, hi;
    a.bounds(lo, hi);
    QCOMPARE(lo, Eigen::Vector3f(-1, -5, -7));
    QCOMPARE(hi, Eigen::Vector3f(4, 2, 6));
  }
  void pathLengthSumsSegments() {
    Trajectory t(3);
    t[1].T_world_body.translation() = Eigen::Vector3d(3, 4, 0);
    t[2].T_world_body.translation() = Eigen::Vector3d(3, 4, 12);
    QCOMPARE(pathLength(t), 17.0);
  }
  void makePoseNormalisesQuaternion() {
    const auto T = makePose({1, 2, 3}, Eigen::Quaterniond(2, 0, 0, 0));
    QVERIFY(T.linear().isApprox(Eigen::Matrix3d::Identity()));
  }
  void progressThrottlesAndCancels() {
    int calls = 0;
    ProgressSink sink([&](double, const std::string&) { ++calls; });
    for (int i = 0; i <= 1000; ++i) sink.report(i / 1000.0, "x");
    QVERIFY2(calls <= 202 && calls >= 100, qPrintable(QString::number(calls)));
    QVERIFY(!sink.cancelled());
    sink.cancel();
    QVERIFY(sink.cancelled());
  }
  void childSinksMapProgressAndSeeTheParentsCancel() {
    double last = -1;
    std::string message;
    ProgressSink root([&](double f, const std::string& m) { last = f, message = m; });
    ProgressSink stage = root.child(0.5, 1.0);
    ProgressSink step = stage.child(0.0, 0.5, "iteration 2: ");
    step.report(0.5, "planes");
    QVERIFY(std::abs(last - 0.625) < 1e-12);  // 0.5 + 0.5 * (0.5 * 0.5)
    QCOMPARE(message, std::string("iteration 2: planes"));
    QVERIFY(!step.cancelled());
    root.cancel();  // the user's Cancel reaches the innermost running loop at once
    QVERIFY(stage.cancelled() && step.cancelled());
    ProgressSink other([](double, const std::string&) {});
    ProgressSink own = other.child(0, 1);
    own.cancel();  // a child's own cancel does not cancel its parent
    QVERIFY(own.cancelled() && !other.cancelled());
  }
};

QTEST_APPLESS_MAIN(TestPointCloud)
#include "test_point_cloud.moc"
