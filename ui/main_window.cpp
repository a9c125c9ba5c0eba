#include "ui/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <memory>

#include "pipeline/workspace.h"
#include "ui/about_dialog.h"
#include "ui/engine_controller.h"
#include "ui/preferences_dialog.h"
#include "ui/rtk_panel.h"
#include "ui/sessions_panel.h"
#include "widgets/point_cloud_viewport.h"

// Resources compiled into a static library must be registered by hand, at global scope.
static void initUiResources() {
  Q_INIT_RESOURCE(resources);
}

namespace umf {
namespace ui {
namespace {
constexpr int kMaxRecent = 8;
const char* kRecentKey = "project/recent";
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  initUiResources();
  setObjectName(QStringLiteral("MainWindow"));
  setWindowTitle(tr("UAV-MapFusion"));
  setWindowIcon(QIcon(QStringLiteral(":/icons/uav-mapfusion.svg")));
  viewport_ = new widgets::PointCloudViewport(this);
  viewport_->setObjectName(QStringLiteral("viewport"));
  setCentralWidget(viewport_);
  engine_ = new EngineController(this);
  createActions();
  createDocks();
  createStatusBar();
  restoreSettings();
  connect(viewport_, &widgets::PointCloudViewport::pointPicked, this, &MainWindow::onPointPicked);
  resize(1280, 800);
}

MainWindow::~MainWindow() = default;

void MainWindow::createActions() {
  auto* file = menuBar()->addMenu(tr("&File"));
  auto* open = file->addAction(tr("&Open Project…"), this, &MainWindow::openProjectDialog);
  open->setShortcut(QKeySequence::Open);
  auto* demo = file->addAction(tr("Load &Demo Project"), this, &MainWindow::loadDemo);
  demo->setObjectName(QStringLiteral("actionLoadDemo"));
  recent_menu_ = file->addMenu(tr("Open &Recent"));
  file->addSeparator();
  auto* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  view_menu_ = menuBar()->addMenu(tr("&View"));
  auto* toolbar = addToolBar(tr("View"));
  toolbar->setObjectName(QStringLiteral("viewToolbar"));
  auto add_view = [&](const QString& text, const QString& shortcut, auto slot) {
    QAction* action = view_menu_->addAction(text, this, slot);
    action->setShortcut(QKeySequence(shortcut));
    toolbar->addAction(action);
    return action;
  };
  add_view(tr("Fit &All"), QStringLiteral("F"), [this] { viewport_->fitAll(); });
  add_view(tr("&Top"), QStringLiteral("7"),
           [this] { viewport_->setView(widgets::ViewDirection::Top); });
  add_view(tr("F&ront"), QStringLiteral("1"),
           [this] { viewport_->setView(widgets::ViewDirection::Front); });
  add_view(tr("&Side"), QStringLiteral("3"),
           [this] { viewport_->setView(widgets::ViewDirection::Side); });
  add_view(tr("&Iso"), QStringLiteral("5"),
           [this] { viewport_->setView(widgets::ViewDirection::Iso); });
  view_menu_->addSeparator();
  toolbar->addSeparator();
  color_combo_ = new QComboBox;
  color_combo_->setObjectName(QStringLiteral("colorMode"));
  color_combo_->addItem(tr("Height"), int(widgets::ColorMode::Height));
  color_combo_->addItem(tr("RGB"), int(widgets::ColorMode::Rgb));
  color_combo_->addItem(tr("Intensity"), int(widgets::ColorMode::Intensity));
  color_combo_->addItem(tr("Session"), int(widgets::ColorMode::Session));
  color_combo_->setToolTip(tr("Colour the points by this attribute"));
  connect(color_combo_, &QComboBox::currentIndexChanged, this, [this](int) {
    viewport_->setColorMode(widgets::ColorMode(color_combo_->currentData().toInt()));
  });
  toolbar->addWidget(new QLabel(tr(" Colour: ")));
  toolbar->addWidget(color_combo_);
  auto* bigger = view_menu_->addAction(
      tr("Larger Points"), this, [this] { viewport_->setPointSize(viewport_->pointSize() + 1); });
  bigger->setShortcut(QKeySequence(QStringLiteral("+")));
  auto* smaller = view_menu_->addAction(
      tr("Smaller Points"), this, [this] { viewport_->setPointSize(viewport_->pointSize() - 1); });
  smaller->setShortcut(QKeySequence(QStringLiteral("-")));
  edl_action_ = view_menu_->addAction(tr("&Eye-Dome Lighting"));
  edl_action_->setCheckable(true);
  connect(edl_action_, &QAction::toggled, viewport_,
          &widgets::PointCloudViewport::setEyeDomeLighting);
  toolbar->addAction(edl_action_);
  view_menu_->addSeparator();

  auto* settings = menuBar()->addMenu(tr("&Settings"));
  settings->addAction(tr("&Preferences…"), this, &MainWindow::showPreferences);
  auto* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About UAV-MapFusion"), this, &MainWindow::showAbout);
}

void MainWindow::createDocks() {
  log_ = new QPlainTextEdit;
  log_->setObjectName(QStringLiteral("log"));
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(10000);
  auto* log_dock = new QDockWidget(tr("Log"), this);
  log_dock->setObjectName(QStringLiteral("logDock"));
  log_dock->setWidget(log_);
  addDockWidget(Qt::BottomDockWidgetArea, log_dock);
  point_info_ = new QLabel(tr("Click a point to inspect it."));
  point_info_->setObjectName(QStringLiteral("pointInfo"));
  point_info_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  point_info_->setMargin(6);
  point_info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* info_dock = new QDockWidget(tr("Point"), this);
  info_dock->setObjectName(QStringLiteral("pointDock"));
  info_dock->setWidget(point_info_);
  addDockWidget(Qt::RightDockWidgetArea, info_dock);
  // Sensible first-start proportions; restoreSettings() overrides them with the saved state.
  QTimer::singleShot(0, this, [this, log_dock, info_dock] {
    if (QSettings().contains(QStringLiteral("window/state"))) return;
    resizeDocks({log_dock}, {120}, Qt::Vertical);
    resizeDocks({info_dock}, {420}, Qt::Horizontal);
  });
  sessions_ = new SessionsPanel;
  auto* sessions_dock = new QDockWidget(tr("Sessions"), this);
  sessions_dock->setObjectName(QStringLiteral("sessionsDock"));
  sessions_dock->setWidget(sessions_);
  addDockWidget(Qt::BottomDockWidgetArea, sessions_dock);
  tabifyDockWidget(log_dock, sessions_dock);
  rtk_ = new RtkPanel;
  auto* rtk_dock = new QDockWidget(tr("RTK alignment"), this);
  rtk_dock->setObjectName(QStringLiteral("rtkDock"));
  rtk_dock->setWidget(rtk_);
  addDockWidget(Qt::RightDockWidgetArea, rtk_dock);
  view_menu_->addAction(log_dock->toggleViewAction());
  view_menu_->addAction(info_dock->toggleViewAction());
  view_menu_->addAction(sessions_dock->toggleViewAction());
  view_menu_->addAction(rtk_dock->toggleViewAction());
}

void MainWindow::createStatusBar() {
  status_text_ = new QLabel(tr("Ready"));
  progress_ = new QProgressBar;
  progress_->setObjectName(QStringLiteral("progress"));
  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(220);
  progress_->setVisible(false);
  cancel_ = new QToolButton;
  cancel_->setObjectName(QStringLiteral("cancel"));
  cancel_->setText(tr("Cancel"));
  cancel_->setToolTip(tr("Cancel the running step; results so far are kept"));
  cancel_->setVisible(false);
  statusBar()->addWidget(status_text_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
  connect(cancel_, &QToolButton::clicked, engine_, &EngineController::cancel);
  connect(engine_, &EngineController::started, this, [this](const QString& title) {
    status_text_->setText(title);
    progress_->setValue(0);
    progress_->setVisible(true);
    cancel_->setVisible(true);
  });
  connect(engine_, &EngineController::progress, this,
          [this](double fraction, const QString& message) {
            progress_->setValue(int(fraction * 1000));
            status_text_->setText(message);
          });
  connect(engine_, &EngineController::finished, this,
          [this](const QString& title, const QString& error, bool cancelled) {
            progress_->setVisible(false);
            cancel_->setVisible(false);
            if (cancelled)
              status_text_->setText(tr("%1: cancelled").arg(title));
            else if (!error.isEmpty())
              logError(QStringLiteral("%1: %2").arg(title, error));
            else
              status_text_->setText(tr("%1: done").arg(title));
          });
}

QString MainWindow::demoFolder() {
  return QStandardPaths::writableLocation(QStandardPaths::CacheLocation) +
         QStringLiteral("/demo-project");
}

void MainWindow::loadDemo() {
  const QString folder = demoFolder();
  auto path = std::make_shared<std::string>();
  engine_->start(
      tr("Preparing the demo project"),
      [folder, path](ProgressSink& progress) {
        QDir().mkpath(folder);
        auto result = pipeline::ensureDemoProject(folder.toStdString(), progress);
        if (!result) return QString::fromStdString(result.error().describe());
        *path = *result;
        return QString();
      },
      [this, path](const QString& error) {
        if (error.isEmpty()) openProject(QString::fromStdString(*path));
      });
}

void MainWindow::openProjectDialog() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open Project"), QString(), tr("UAV-MapFusion projects (*.umf.json *.json)"));
  if (!path.isEmpty()) openProject(path);
}

void MainWindow::openProject(const QString& path) {
  auto workspace = std::make_shared<pipeline::Workspace>();
  const bool started = engine_->start(
      tr("Opening %1").arg(QFileInfo(path).fileName()),
      [path, workspace](ProgressSink& progress) {
        auto opened = pipeline::openWorkspace(path.toStdString(), {}, progress);
        if (!opened) return QString::fromStdString(opened.error().describe());
        *workspace = std::move(*opened);
        return QString();
      },
      [this, workspace](const QString& error) {
        if (error.isEmpty()) showWorkspace(workspace);
      });
  if (!started) logError(tr("Busy: %1 is still running").arg(engine_->currentTitle()));
}

void MainWindow::showWorkspace(std::shared_ptr<pipeline::Workspace> workspace) {
  workspace_ = workspace;
  for (const auto& e : workspace->errors) logError(QString::fromStdString(e));
  for (const auto& s : workspace->summaries)
    for (const auto& w : s.warnings) logMessage(tr("warning: %1").arg(QString::fromStdString(w)));
  sessions_->setSessions(workspace->summaries);
  rtk_->setWorkspace(workspace);
  color_combo_->setCurrentIndex(color_combo_->findData(int(widgets::ColorMode::Session)));
  showCloud(workspace->preview, QString::fromStdString(workspace->project.name));
  viewport_->setColorMode(widgets::ColorMode::Session);
  viewport_->setView(widgets::ViewDirection::Iso);
  setWindowTitle(tr("%1 — UAV-MapFusion").arg(QString::fromStdString(workspace->project.name)));
  addRecentProject(QString::fromStdString(workspace->project_path));
}

void MainWindow::showCloud(const PointCloud& cloud, const QString& title) {
  viewport_->setCloud(cloud);
  viewport_->setColorMode(widgets::ColorMode(color_combo_->currentData().toInt()));
  logMessage(tr("Showing %1: %2 points").arg(title).arg(cloud.size()));
}

void MainWindow::logMessage(const QString& text) {
  log_->appendPlainText(QStringLiteral("%1  %2").arg(
      QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss")), text));
}

void MainWindow::logError(const QString& text) {
  logMessage(tr("ERROR: %1").arg(text));
  status_text_->setText(text);
  if (!qEnvironmentVariableIsSet("UMF_NO_DIALOGS"))
    QMessageBox::warning(this, tr("UAV-MapFusion"), text);
}

QString MainWindow::logText() const {
  return log_->toPlainText();
}

void MainWindow::onPointPicked(const widgets::PickResult& r) {
  QString text = tr("<b>Point %1</b><br>x %2 m<br>y %3 m<br>z %4 m<br>intensity %5")
                     .arg(r.index)
                     .arg(r.position.x(), 0, 'f', 3)
                     .arg(r.position.y(), 0, 'f', 3)
                     .arg(r.position.z(), 0, 'f', 3)
                     .arg(r.intensity, 0, 'f', 1);
  if (r.session_id) text += tr("<br>session %1").arg(r.session_id);
  for (const auto& [name, value] : r.scalars)
    text += QStringLiteral("<br>%1 %2").arg(name).arg(value);
  point_info_->setText(text);
}

void MainWindow::showAbout() {
  AboutDialog(this).exec();
}

void MainWindow::showPreferences() {
  PreferencesDialog(this).exec();
}

QStringList MainWindow::recentProjects() const {
  return QSettings().value(QString::fromLatin1(kRecentKey)).toStringList();
}

void MainWindow::addRecentProject(const QString& path) {
  QStringList recent = recentProjects();
  const QString absolute = QFileInfo(path).absoluteFilePath();
  recent.removeAll(absolute);
  recent.prepend(absolute);
  while (recent.size() > kMaxRecent) recent.removeLast();
  QSettings().setValue(QString::fromLatin1(kRecentKey), recent);
  updateRecentMenu();
}

void MainWindow::updateRecentMenu() {
  recent_menu_->clear();
  const QStringList recent = recentProjects();
  for (const QString& path : recent)
    recent_menu_->addAction(QFileInfo(path).fileName())->setData(path);
  recent_menu_->setEnabled(!recent.isEmpty());
}

void MainWindow::restoreSettings() {
  QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  viewport_->setPointSize(settings.value(QStringLiteral("view/pointSize"), 2.0).toFloat());
  edl_action_->setChecked(settings.value(QStringLiteral("view/edl"), false).toBool());
  updateRecentMenu();
}

void MainWindow::saveSettings() const {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  settings.setValue(QStringLiteral("view/pointSize"), viewport_->pointSize());
  settings.setValue(QStringLiteral("view/edl"), edl_action_->isChecked());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  engine_->cancel();
  saveSettings();
  event->accept();
}

}  // namespace ui
}  // namespace umf
