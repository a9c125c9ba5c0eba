#pragma once
// What every GUI test sets up: settings of its own (test mode, emptied), no modal dialogs, and
// a QApplication whose default OpenGL format suits VTK.
#include <QApplication>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest>

#include "widgets/point_cloud_viewport.h"

namespace umf::test {

/// Empty settings of the test's own (`name`), and the application's "no dialogs" mode.
inline void isolateGuiTest(const QString& name) {
  QStandardPaths::setTestModeEnabled(true);
  QCoreApplication::setOrganizationName(QStringLiteral("UAV-MapFusion-Test"));
  QCoreApplication::setApplicationName(name);
  QSettings().clear();
  qputenv("UMF_NO_DIALOGS", "1");
}

}  // namespace umf::test

/// main() of a GUI test: the VTK surface format must be set before the QApplication exists.
#define UMF_GUI_TEST_MAIN(TestClass)               \
  int main(int argc, char** argv) {                \
    umf::widgets::setDefaultSurfaceFormatForVtk(); \
    QApplication app(argc, argv);                  \
    TestClass test;                                \
    return QTest::qExec(&test, argc, argv);        \
  }
