// uav-mapfusion: the desktop application.
#include <QApplication>
#include <QCommandLineParser>
#include <QSettings>
#include <QTimer>
#include <cstdio>
#include <exception>

#include "common/memory.h"
#include "common/versions.h"
#include "ui/language.h"
#include "ui/main_window.h"
#include "widgets/point_cloud_viewport.h"

namespace {

// The language chosen in Settings → Preferences (the system's when none was chosen).
void installTranslator() {
  umf::ui::setApplicationLanguage(QSettings().value(QStringLiteral("ui/language")).toString());
}

}  // namespace

int runApplication(int argc, char** argv);

// The exception barrier of the desktop application: the engine worker catches what its jobs
// throw; what escapes start-up or the event loop ends with one line and status 1.
int main(int argc, char** argv) {
  umf::keepFreedMemoryForReuse();
  try {
    return runApplication(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "uav-mapfusion: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "uav-mapfusion: internal error (unknown exception)\n");
  }
  return 1;
}

int runApplication(int argc, char** argv) {
  // --version must work without a display (e.g. right after installing the .deb).
  for (int i = 1; i < argc; ++i)
    if (QByteArray(argv[i]) == "--version") {
      std::printf("uav-mapfusion %s\n", umf::projectVersion().c_str());
      return 0;
    }
  umf::widgets::setDefaultSurfaceFormatForVtk();
  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("UAV-MapFusion"));
  QApplication::setApplicationName(QStringLiteral("uav-mapfusion"));
  QApplication::setApplicationVersion(QString::fromStdString(umf::projectVersion()));
  installTranslator();

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QApplication::translate("main", "Multi-session UAV LiDAR map fusion"));
  parser.addHelpOption();
  parser.addVersionOption();
  QCommandLineOption demo(QStringLiteral("demo"),
                          QApplication::translate("main", "Open the built-in demo project."));
  QCommandLineOption screenshot(
      QStringLiteral("screenshot"),
      QApplication::translate("main", "Save a screenshot of the main window and quit."),
      QStringLiteral("file.png"));
  parser.addOption(demo);
  parser.addOption(screenshot);
  parser.addPositionalArgument(QStringLiteral("project"),
                               QApplication::translate("main", "A project file to open."));
  parser.process(app);

  umf::ui::MainWindow window;
  window.show();
  if (!parser.positionalArguments().isEmpty())
    window.openProject(parser.positionalArguments().first());
  else if (parser.isSet(demo) || parser.isSet(screenshot))
    window.loadDemo();
  if (parser.isSet(screenshot)) {
    const QString path = parser.value(screenshot);
    QObject::connect(window.viewport(), &umf::widgets::PointCloudViewport::frameRendered, &window,
                     [&window, path] {
                       if (window.viewport()->pointCount() == 0) return;
                       QTimer::singleShot(300, &window, [&window, path] {
                         window.grab().save(path);
                         QApplication::quit();
                       });
                     });
  }
  return app.exec();
}
