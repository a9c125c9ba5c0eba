#include <sys/stat.h>

#include <QProcess>
#include <QtTest>
#include <filesystem>
#include <fstream>

#include "pipeline/input_check.h"

using namespace umf;
namespace fs = std::filesystem;

// The malformed-input corpus (tests/data/malformed, written by its generate.py): every case goes
// through the readers and through `uav-mapfusion-cli check`, and must give the expected exit
// status and message, never a crash, a hang or an exception.
class TestMalformed : public QObject {
  Q_OBJECT
  const QString corpus_ = QStringLiteral(UMF_SOURCE_DIR "/tests/data/malformed");
  const QString cli_ = QStringLiteral(UMF_BINARY_DIR "/app/uav-mapfusion-cli");

  struct Case {
    QString path;
    int status = 0;
    QString fragment;
  };

  QList<Case> cases() const {
    QList<Case> out;
    QFile file(corpus_ + "/cases.tsv");
    if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) return out;
    while (!file.atEnd()) {
      const QString line = QString::fromUtf8(file.readLine()).chopped(1);
      if (line.isEmpty() || line.startsWith('#')) continue;
      const QStringList cells = line.split('\t');
      if (cells.size() == 3) out.push_back({cells[0], cells[1].toInt(), cells[2]});
    }
    return out;
  }

  void addRows() {
    QTest::addColumn<QString>("path");
    QTest::addColumn<int>("status");
    QTest::addColumn<QString>("fragment");
    for (const Case& c : cases())
      QTest::newRow(qPrintable(c.path)) << c.path << c.status << c.fragment;
  }

  static QString text(const pipeline::InputCheck& check) {
    QStringList lines;
    for (const auto& w : check.warnings) lines << QString::fromStdString(w);
    if (!check.ok) lines << QString::fromStdString(check.error.describe());
    lines << QString::fromStdString(check.summary);
    return lines.join('\n');
  }

 private Q_SLOTS:
  void corpusIsLargeAndCoversEveryReader() {
    const auto all = cases();
    QVERIFY2(all.size() >= 60, qPrintable(QString::number(all.size())));
    for (const char* kind : {"pcd/", "tum/", "rtk-csv/", "nmea/", "rosbag/", "las/", "project/",
                             "session/", "valid/"}) {
      const auto n = std::count_if(all.begin(), all.end(),
                                   [&](const Case& c) { return c.path.startsWith(kind); });
      QVERIFY2(n >= 5, kind);  // valid/: the readers accept good data, and the fuzzers start there
    }
  }

  void throughTheReaders_data() { addRows(); }
  void throughTheReaders() {
    QFETCH(QString, path);
    QFETCH(int, status);
    QFETCH(QString, fragment);
    const auto check = pipeline::checkInput((corpus_ + "/" + path).toStdString());
    QCOMPARE(check.ok, status == 0);
    QVERIFY2(text(check).contains(fragment), qPrintable(text(check)));
  }

  void throughTheCli_data() { addRows(); }
  void throughTheCli() {
    QFETCH(QString, path);
    QFETCH(int, status);
    QFETCH(QString, fragment);
    QProcess cli;
    cli.setWorkingDirectory(corpus_);
    cli.start(cli_, {QStringLiteral("check"), path});
    QVERIFY(cli.waitForFinished(60000));
    QCOMPARE(cli.exitStatus(), QProcess::NormalExit);  // no signal: no abort, no segfault
    const QString err = QString::fromUtf8(cli.readAllStandardError());
    const QString out = QString::fromUtf8(cli.readAllStandardOutput());
    QCOMPARE(cli.exitCode(), status);
    QVERIFY2((err + out).contains(fragment), qPrintable(err + out));
    QVERIFY2(!err.contains("internal error"), qPrintable(err));
  }

  void fifoAndDeviceAreRefusedWithoutBlocking() {
    const auto dir = fs::path(UMF_TEST_ARTIFACTS) / "malformed";
    fs::create_directories(dir);
    const auto fifo = (dir / "rtk.nmea").string();
    fs::remove(fifo);
    QCOMPARE(::mkfifo(fifo.c_str(), 0600), 0);
    auto check = pipeline::checkInput(fifo);  // would block forever if it were opened
    QVERIFY(!check.ok);
    QVERIFY(text(check).contains("is a FIFO (named pipe), not a regular file"));
    fs::remove(fifo);
    check = pipeline::checkInput("/dev/zero.pcd");
    QVERIFY(!check.ok);
    QVERIFY(text(check).contains("no such file"));
    const auto device = (dir / "zero.pcd").string();
    fs::remove(device);
    fs::create_symlink("/dev/zero", device);
    check = pipeline::checkInput(device);
    QVERIFY(text(check).contains("is a device, not a regular file"));
  }

  void usageErrorsExitTwoBeforeAnyWork() {
    auto run = [&](const QStringList& args) {
      QProcess cli;
      cli.start(cli_, args);
      cli.waitForFinished(60000);
      return std::make_pair(cli.exitCode(), QString::fromUtf8(cli.readAllStandardError()));
    };
    auto [code, err] =
        run({"run", "--preset", "small", "--out", "/nonexistent", "--stride", "abc"});
    QCOMPARE(code, 2);
    QVERIFY2(err.contains("option --stride: 'abc' is not a whole number in 1..100000"),
             qPrintable(err));
    // Checked before the (slow) preset simulation or import: exit 2 at once.
    std::tie(code, err) = run({"run", "--preset", "no-such", "--out", "/nonexistent", "--set",
                               "fine.no_such_parameter=3"});
    QCOMPARE(code, 2);
    QVERIFY2(err.contains("no parameter fine.no_such_parameter"), qPrintable(err));
    std::tie(code, err) =
        run({"run", "--preset", "no-such", "--out", "/nonexistent", "--until", "bogus"});
    QCOMPARE(code, 2);
    QVERIFY2(err.contains("unknown stage 'bogus'"), qPrintable(err));
    std::tie(code, err) =
        run({"run", "--preset", "no-such", "--out", "/nonexistent", "--formats", "las,laz"});
    QCOMPARE(code, 2);
    QVERIFY2(err.contains("unknown map format 'laz'"), qPrintable(err));
    std::tie(code, err) = run({"simulate", "--preset", "small", "--scale", "0", "--out", "/x"});
    QCOMPARE(code, 2);
    QVERIFY2(err.contains("option --scale: '0'"), qPrintable(err));
    std::tie(code, err) = run({"robustness", "--count", "-3"});
    QCOMPARE(code, 2);
    QVERIFY(err.contains("option --count: '-3'"));
    std::tie(code, err) = run({"run", "--clock-offset", "1e400"});
    QCOMPARE(code, 2);
    std::tie(code, err) = run({"check"});
    QCOMPARE(code, 2);
    std::tie(code, err) = run({"no-such-command"});
    QCOMPARE(code, 2);
  }
};

QTEST_GUILESS_MAIN(TestMalformed)
#include "test_malformed.moc"
