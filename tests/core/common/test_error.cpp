#include <QtTest>

#include "common/error.h"

using namespace umf;

class TestError : public QObject {
  Q_OBJECT
 private Q_SLOTS:
  void describeNamesFileAndLine() {
    const Error e{ErrorCode::BadValue, "not a number", "poses.txt", 12, -1};
    QCOMPARE(QString::fromStdString(e.describe()), QStringLiteral("poses.txt:12: not a number"));
  }
  void describeNamesByteOffset() {
    const Error e{ErrorCode::Truncated, "data ends early", "scan.pcd", -1, 4096};
    QCOMPARE(QString::fromStdString(e.describe()),
             QStringLiteral("scan.pcd: byte 4096: data ends early"));
  }
  void expectedCarriesError() {
    Expected<int> value = fail(ErrorCode::FileNotFound, "missing", "a.txt");
    QVERIFY(!value);
    QCOMPARE(value.error().code, ErrorCode::FileNotFound);
    QCOMPARE(QString(toString(value.error().code)), QStringLiteral("file not found"));
  }
};

QTEST_APPLESS_MAIN(TestError)
#include "test_error.moc"
