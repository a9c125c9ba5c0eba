#pragma once
// Runs the independent LAS 1.4 reader (npm package copc, tests/validators/check_las.mjs) on a
// file against the expected header and points; fails the calling test with its output on a
// mismatch, skips it when the package is not installed (fails instead under CI).
#include <QFile>
#include <QProcess>
#include <QtTest>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace umf::test {

inline void validateWithCopc(const std::string& las, const nlohmann::json& expected) {
  const QString validators = QStringLiteral(UMF_SOURCE_DIR "/tests/validators");
  if (!QFile::exists(validators + "/node_modules/copc/package.json")) {
    if (qEnvironmentVariableIsSet("CI"))
      QFAIL("npm package copc missing: run scripts/install-deps.sh");
    QSKIP("npm package copc not installed (scripts/install-deps.sh installs it)");
  }
  const std::string expected_path = las + ".expected.json";
  std::ofstream(expected_path) << expected.dump();
  QProcess node;
  node.setProcessChannelMode(QProcess::MergedChannels);
  node.start(QStringLiteral("node"), {validators + "/check_las.mjs", QString::fromStdString(las),
                                      QString::fromStdString(expected_path)});
  QVERIFY(node.waitForFinished(120000));
  const QString output = QString::fromUtf8(node.readAll());
  qInfo().noquote() << "copc:" << output.trimmed();
  QVERIFY2(node.exitCode() == 0, qPrintable(output));
}

}  // namespace umf::test
