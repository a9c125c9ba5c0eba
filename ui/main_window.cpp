#include "ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QColorDialog>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QLabel>
#include <QLineF>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QUndoStack>
#include <QUndoView>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "common/atomic_file.h"
#include "pipeline/workspace.h"
#include "report/accuracy_report.h"
#include "ui/about_dialog.h"
#include "ui/checkpoints_panel.h"
#include "ui/cluster_dialog.h"
#include "ui/engine_controller.h"
#include "ui/export_dialog.h"
#include "ui/loop_text.h"
#include "ui/loops_panel.h"
#include "ui/optimisation_panel.h"
#include "ui/overlap_panel.h"
#include "ui/overlay_lines.h"
#include "ui/pipeline_controller.h"
#include "ui/preferences_dialog.h"
#include "ui/project_document.h"
#include "ui/rtk_panel.h"
#include "ui/scene_graph_panel.h"
#include "ui/sessions_panel.h"
#include "widgets/html_pdf.h"
#include "widgets/point_cloud_viewport.h"
#include "widgets/retranslator.h"

// Resources compiled into a static library must be registered by hand, at global scope.
static void initUiResources() {
  Q_INIT_RESOURCE(resources);
}

namespace umf {
namespace ui {
namespace {
constexpr int kMaxRecent = 8;
const char* kRecentKey = "project/recent";

bool dialogsAllowed() {
  return !qEnvironmentVariableIsSet("UMF_NO_DIALOGS");
}

// Where an untitled project keeps its result cache.
QString untitledPath() {
  return QStandardPaths::writableLocation(QStandardPaths::CacheLocation) +
         QStringLiteral("/untitled/untitled.umf.json");
}
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  initUiResources();
  texts_ = std::make_unique<widgets::Retranslator>(&staticMetaObject);
  setObjectName(QStringLiteral("MainWindow"));
  setWindowIcon(QIcon(QStringLiteral(":/icons/uav-mapfusion.svg")));
  setAcceptDrops(true);
  viewport_ = new widgets::PointCloudViewport(this);
  viewport_->setObjectName(QStringLiteral("viewport"));
  setCentralWidget(viewport_);
  engine_ = new EngineController(this);
  document_ = new ProjectDocument(this);
  pipeline_ = new PipelineController(engine_, document_, this);
  createDocks();
  createActions();
  createStatusBar();
  connectDocument();
  restoreSettings();
  connect(viewport_, &widgets::PointCloudViewport::pointPicked, this, &MainWindow::onPointPicked);
  connect(viewport_, &widgets::PointCloudViewport::clicked, this, &MainWindow::onViewportClicked);
  updateTitle();
  if (!QSettings().contains(QStringLiteral("window/geometry")))
    fitToScreen(screen() ? screen()->availableGeometry() : QRect(0, 0, 1280, 800));
}

void MainWindow::fitToScreen(const QRect& available) {
  // Most of the screen, a margin for the window frame; never below the smallest laptop panel.
  const QSize size(std::max(1024, int(available.width() * 0.96)),
                   std::max(700, int(available.height() * 0.94)));
  resize(size);
  move(available.topLeft() + QPoint((available.width() - size.width()) / 2, 0));
  // The viewport keeps the larger share; docks get room in proportion, within readable bounds.
  const int right = std::clamp(int(size.width() * 0.36), 480, 760);
  const int bottom = std::clamp(int(size.height() * 0.28), 190, 380);
  auto proportion_docks = [this, right, bottom] {
    if (auto* dock = findChild<QDockWidget*>(QStringLiteral("optimisationDock")))
      resizeDocks({dock}, {right}, Qt::Horizontal);
    if (auto* dock = findChild<QDockWidget*>(QStringLiteral("sessionsDock")))
      resizeDocks({dock}, {bottom}, Qt::Vertical);
  };
  proportion_docks();
  QTimer::singleShot(0, this, proportion_docks);  // again once the layout has run
}

MainWindow::~MainWindow() = default;

QDockWidget* MainWindow::addDock(QWidget* widget, const char* title, const QString& name,
                                 Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(this);
  texts_->set(dock, "windowTitle", title);
  dock->setObjectName(name);
  // A panel taller or wider than its dock scrolls instead of forcing the window past the
  // screen (the docks' minimum sizes add up: right group + bottom group + chrome).
  if (qobject_cast<QAbstractScrollArea*>(widget) || qobject_cast<QLabel*>(widget)) {
    dock->setWidget(widget);
  } else {
    auto* scroll = new QScrollArea;
    scroll->setObjectName(name + QStringLiteral("Scroll"));
    scroll->setWidget(widget);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    dock->setWidget(scroll);
  }
  addDockWidget(area, dock);
  return dock;
}

template <class Slot>
QAction* MainWindow::menuAction(QMenu* menu, const char* source, Slot slot) {
  QAction* action = menu->addAction(QString(), this, slot);
  texts_->set(action, "text", source);
  return action;
}

QMenu* MainWindow::menu(const char* source) {
  QMenu* created = menuBar()->addMenu(QString());
  texts_->set(created, "title", source);
  return created;
}

void MainWindow::createActions() {
  auto* file = menu(QT_TR_NOOP("&File"));
  menuAction(file, QT_TR_NOOP("&New Project"), &MainWindow::newProject)
      ->setShortcut(QKeySequence::New);
  menuAction(file, QT_TR_NOOP("&Open Project…"), &MainWindow::openProjectDialog)
      ->setShortcut(QKeySequence::Open);
  menuAction(file, QT_TR_NOOP("Load &Demo Project"), &MainWindow::loadDemo)
      ->setObjectName(QStringLiteral("actionLoadDemo"));
  recent_menu_ = file->addMenu(QString());
  texts_->set(recent_menu_, "title", QT_TR_NOOP("Open &Recent"));
  connect(recent_menu_, &QMenu::triggered, this,
          [this](QAction* a) { openProject(a->data().toString()); });
  menuAction(file, QT_TR_NOOP("&Save"), &MainWindow::saveProject)->setShortcut(QKeySequence::Save);
  menuAction(file, QT_TR_NOOP("Save &As…"), [this] {
    saveProjectAs();
  })->setShortcut(QKeySequence::SaveAs);
  file->addSeparator();
  menuAction(file, QT_TR_NOOP("Add Session &Folders…"), &MainWindow::addSessionsDialog);
  menuAction(file, QT_TR_NOOP("Remove Selected Session"), &MainWindow::removeSelectedSession);
  file->addSeparator();
  menuAction(file, QT_TR_NOOP("&Export Map and Trajectories…"), [this] {
    showExportDialog();
  })->setShortcut(QKeySequence(QStringLiteral("Ctrl+E")));
  menuAction(file, QT_TR_NOOP("Import &Checkpoints…"), &MainWindow::importCheckpointsDialog)
      ->setObjectName(QStringLiteral("actionImportCheckpoints"));
  menuAction(file, QT_TR_NOOP("Export Accuracy &Report…"), [this] {
    exportReportDialog();
  })->setObjectName(QStringLiteral("actionExportReport"));
  file->addSeparator();
  menuAction(file, QT_TR_NOOP("&Quit"), &QWidget::close)->setShortcut(QKeySequence::Quit);

  auto* edit = menu(QT_TR_NOOP("&Edit"));
  createUndoActions(edit);

  auto* run = menu(QT_TR_NOOP("&Pipeline"));
  menuAction(run, QT_TR_NOOP("Run &Scene Graph"),
             [this] { pipeline_->runStage(pipeline::Stage::SceneGraph); });
  menuAction(run, QT_TR_NOOP("Run &RTK Alignment"),
             [this] { pipeline_->runStage(pipeline::Stage::Rtk); });
  menuAction(run, QT_TR_NOOP("Run &Coarse Optimisation"),
             [this] { pipeline_->runStage(pipeline::Stage::Coarse); });
  menuAction(run, QT_TR_NOOP("&Fine: One Step"), [this] { pipeline_->stepFine(); });
  menuAction(run, QT_TR_NOOP("Fine: To Con&vergence"), [this] {
    pipeline_->runStage(pipeline::Stage::Fine);
  })->setShortcut(QKeySequence(QStringLiteral("F5")));
  run->addSeparator();
  menuAction(run, QT_TR_NOOP("Run on C&luster…"), [this] {
    showClusterDialog();
  })->setObjectName(QStringLiteral("actionRunOnCluster"));
  run->addSeparator();
  QAction* cancel = run->addAction(QString(), engine_, &EngineController::cancel);
  texts_->set(cancel, "text", QT_TR_NOOP("Cancel the Running Step"));
  cancel->setShortcut(QKeySequence(QStringLiteral("Esc")));

  view_menu_ = menu(QT_TR_NOOP("&View"));
  auto* toolbar = addToolBar(QString());
  texts_->set(toolbar, "windowTitle", QT_TR_NOOP("View"));
  toolbar->setObjectName(QStringLiteral("viewToolbar"));
  auto add_view = [&](const char* source, const QString& shortcut, auto slot) {
    QAction* action = menuAction(view_menu_, source, slot);
    action->setShortcut(QKeySequence(shortcut));
    toolbar->addAction(action);
    return action;
  };
  add_view(QT_TR_NOOP("Fit &All"), QStringLiteral("F"), [this] { viewport_->fitAll(); });
  add_view(QT_TR_NOOP("&Top"), QStringLiteral("7"),
           [this] { viewport_->setView(widgets::ViewDirection::Top); });
  add_view(QT_TR_NOOP("F&ront"), QStringLiteral("1"),
           [this] { viewport_->setView(widgets::ViewDirection::Front); });
  add_view(QT_TR_NOOP("&Side"), QStringLiteral("3"),
           [this] { viewport_->setView(widgets::ViewDirection::Side); });
  add_view(QT_TR_NOOP("&Iso"), QStringLiteral("5"),
           [this] { viewport_->setView(widgets::ViewDirection::Iso); });
  view_menu_->addSeparator();
  toolbar->addSeparator();
  createColourCombo(toolbar);
  before_action_ = view_menu_->addAction(QString());
  texts_->set(before_action_, "text", QT_TR_NOOP("Show &Before the Last Step"));
  texts_->set(before_action_, "toolTip",
              QT_TR_NOOP("Toggle between the map before and after the last step"));
  before_action_->setObjectName(QStringLiteral("actionBefore"));
  before_action_->setCheckable(true);
  before_action_->setShortcut(QKeySequence(QStringLiteral("B")));
  connect(before_action_, &QAction::toggled, this, &MainWindow::showBefore);
  toolbar->addAction(before_action_);
  overlays_action_ = view_menu_->addAction(QString());
  texts_->set(overlays_action_, "text", QT_TR_NOOP("Trajectories and &Loops"));
  texts_->set(overlays_action_, "toolTip",
              QT_TR_NOOP("Trajectories in their session's colour, stretches held by no fixed RTK "
                         "and no loop in orange, accepted loops yellow, rejected ones red"));
  overlays_action_->setCheckable(true);
  overlays_action_->setChecked(true);
  connect(overlays_action_, &QAction::toggled, this, [this] { refreshViewport(); });
  toolbar->addAction(overlays_action_);
  menuAction(view_menu_, QT_TR_NOOP("Larger Points"), [this] {
    viewport_->setPointSize(viewport_->pointSize() + 1);
  })->setShortcut(QKeySequence(QStringLiteral("+")));
  menuAction(view_menu_, QT_TR_NOOP("Smaller Points"), [this] {
    viewport_->setPointSize(viewport_->pointSize() - 1);
  })->setShortcut(QKeySequence(QStringLiteral("-")));
  edl_action_ = view_menu_->addAction(QString());
  texts_->set(edl_action_, "text", QT_TR_NOOP("&Eye-Dome Lighting"));
  edl_action_->setCheckable(true);
  connect(edl_action_, &QAction::toggled, viewport_,
          &widgets::PointCloudViewport::setEyeDomeLighting);
  toolbar->addAction(edl_action_);
  menuAction(view_menu_, QT_TR_NOOP("Show the &Map"), [this] {
    if (pick_step_ != 0) return cancelManualLoopPick();
    refreshViewport();
  });
  view_menu_->addSeparator();
  for (auto* dock : findChildren<QDockWidget*>()) view_menu_->addAction(dock->toggleViewAction());

  auto* settings = menu(QT_TR_NOOP("&Settings"));
  menuAction(settings, QT_TR_NOOP("&Preferences…"), &MainWindow::showPreferences)
      ->setObjectName(QStringLiteral("actionPreferences"));
  auto* help = menu(QT_TR_NOOP("&Help"));
  menuAction(help, QT_TR_NOOP("&About UAV-MapFusion"), &MainWindow::showAbout);
}

// Undo and Redo name the decision they undo or redo ("Undo Reject loop 12"), in the language
// of the moment (QUndoStack's own actions keep the prefix they were made with).
void MainWindow::createUndoActions(QMenu* edit) {
  QUndoStack* stack = document_->undoStack();
  QAction* undo = edit->addAction(QString(), stack, &QUndoStack::undo);
  undo->setShortcut(QKeySequence::Undo);
  undo->setObjectName(QStringLiteral("actionUndo"));
  QAction* redo = edit->addAction(QString(), stack, &QUndoStack::redo);
  redo->setShortcut(QKeySequence::Redo);
  redo->setObjectName(QStringLiteral("actionRedo"));
  auto update = [undo, redo, stack] {
    undo->setEnabled(stack->canUndo());
    redo->setEnabled(stack->canRedo());
    undo->setText(stack->undoText().isEmpty() ? tr("&Undo")
                                              : tr("&Undo %1").arg(stack->undoText()));
    redo->setText(stack->redoText().isEmpty() ? tr("&Redo")
                                              : tr("&Redo %1").arg(stack->redoText()));
  };
  for (auto signal : {&QUndoStack::canUndoChanged, &QUndoStack::canRedoChanged})
    connect(stack, signal, this, update);
  for (auto signal : {&QUndoStack::undoTextChanged, &QUndoStack::redoTextChanged})
    connect(stack, signal, this, update);
  texts_->add(undo, update);
}

void MainWindow::createColourCombo(QToolBar* toolbar) {
  color_combo_ = new QComboBox;
  color_combo_->setObjectName(QStringLiteral("colorMode"));
  for (int mode : {int(widgets::ColorMode::Height), int(widgets::ColorMode::Rgb),
                   int(widgets::ColorMode::Intensity), int(widgets::ColorMode::Session),
                   int(widgets::ColorMode::Scalar), int(widgets::ColorMode::Scalar)})
    color_combo_->addItem(QString(), mode);
  texts_->add(color_combo_, [this] {
    color_combo_->setItemData(4, sigmaField(), Qt::UserRole + 1);  // the colour bar's title
    color_combo_->setItemData(5, residualField(), Qt::UserRole + 1);
    const QStringList names = {
        tr("Height"),      tr("RGB"), tr("Intensity"), tr("Session"), tr("RTK uncertainty σ"),
        tr("RTK residual")};
    for (int i = 0; i < names.size(); ++i) color_combo_->setItemText(i, names[i]);
  });
  texts_->set(color_combo_, "toolTip", QT_TR_NOOP("Colour the points by this attribute"));
  connect(color_combo_, &QComboBox::currentIndexChanged, this, [this](int) { applyColorMode(); });
  auto* label = new QLabel;
  texts_->set(label, "text", QT_TR_NOOP(" Colour: "));
  toolbar->addWidget(label);
  toolbar->addWidget(color_combo_);
}

void MainWindow::createDocks() {
  log_ = new QPlainTextEdit;
  log_->setObjectName(QStringLiteral("log"));
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(10000);
  log_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));  // the timing tables
  auto* log_dock =
      addDock(log_, QT_TR_NOOP("Log"), QStringLiteral("logDock"), Qt::BottomDockWidgetArea);
  point_info_ = new QLabel;
  texts_->add(point_info_, [this] {
    if (!point_info_->property("picked").toBool())
      point_info_->setText(tr("Click a point to inspect it."));
  });
  point_info_->setObjectName(QStringLiteral("pointInfo"));
  point_info_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  point_info_->setMargin(6);
  point_info_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* info_dock = addDock(point_info_, QT_TR_NOOP("Point"), QStringLiteral("pointDock"),
                            Qt::RightDockWidgetArea);
  sessions_ = new SessionsPanel;
  auto* sessions_dock = addDock(sessions_, QT_TR_NOOP("Sessions"), QStringLiteral("sessionsDock"),
                                Qt::BottomDockWidgetArea);
  loops_ = new LoopsPanel(document_, pipeline_);
  auto* loops_dock = addDock(loops_, QT_TR_NOOP("Loop review"), QStringLiteral("loopsDock"),
                             Qt::BottomDockWidgetArea);
  overlap_ = new OverlapPanel;
  auto* overlap_dock = addDock(overlap_, QT_TR_NOOP("Overlap QA"), QStringLiteral("overlapDock"),
                               Qt::BottomDockWidgetArea);
  checkpoints_ = new CheckpointsPanel;
  auto* checkpoints_dock = addDock(checkpoints_, QT_TR_NOOP("Checkpoints"),
                                   QStringLiteral("checkpointsDock"), Qt::BottomDockWidgetArea);
  tabifyDockWidget(log_dock, sessions_dock);
  tabifyDockWidget(sessions_dock, loops_dock);
  tabifyDockWidget(loops_dock, overlap_dock);
  tabifyDockWidget(overlap_dock, checkpoints_dock);
  sessions_dock->raise();
  optimisation_ = new OptimisationPanel(document_, pipeline_);
  auto* optim_dock = addDock(optimisation_, QT_TR_NOOP("Optimisation"),
                             QStringLiteral("optimisationDock"), Qt::RightDockWidgetArea);
  graph_panel_ = new SceneGraphPanel;
  auto* graph_dock = addDock(graph_panel_, QT_TR_NOOP("Scene graph"),
                             QStringLiteral("sceneGraphDock"), Qt::RightDockWidgetArea);
  rtk_ = new RtkPanel;
  auto* rtk_dock = addDock(rtk_, QT_TR_NOOP("RTK alignment"), QStringLiteral("rtkDock"),
                           Qt::RightDockWidgetArea);
  undo_view_ = new QUndoView(document_->undoStack());
  undo_view_->setObjectName(QStringLiteral("undoView"));
  texts_->add(undo_view_, [this] { undo_view_->setEmptyLabel(tr("<opened project>")); });
  auto* undo_dock = addDock(undo_view_, QT_TR_NOOP("History"), QStringLiteral("historyDock"),
                            Qt::RightDockWidgetArea);
  tabifyDockWidget(info_dock, optim_dock);
  tabifyDockWidget(optim_dock, graph_dock);
  tabifyDockWidget(graph_dock, rtk_dock);
  tabifyDockWidget(rtk_dock, undo_dock);
  optim_dock->raise();
  connect(graph_panel_, &SceneGraphPanel::showLoopSubmaps, this, &MainWindow::showLoopSubmaps);
  connect(loops_, &LoopsPanel::showLoopSubmaps, this, &MainWindow::showLoopSubmaps);
  connect(loops_, &LoopsPanel::pickManualLoopRequested, this, &MainWindow::startManualLoopPick);
  connect(overlap_, &OverlapPanel::drapeRequested, this, &MainWindow::drapeOverlap);
  connect(checkpoints_, &CheckpointsPanel::importRequested, this,
          &MainWindow::importCheckpointsDialog);
  connect(checkpoints_, &CheckpointsPanel::markersToggled, this,
          &MainWindow::refreshCheckpointMarkers);
  connect(checkpoints_, &CheckpointsPanel::accuracyClassChanged, this,
          [this](double rmse_v_m, double rmse_h_m) {
            auto settings = document_->project().export_settings;
            if (settings.class_rmse_v_m == rmse_v_m && settings.class_rmse_h_m == rmse_h_m) return;
            settings.class_rmse_v_m = rmse_v_m, settings.class_rmse_h_m = rmse_h_m;
            document_->setExportSettings(settings);
          });
  connect(sessions_, &SessionsPanel::visibilityToggled, document_,
          &ProjectDocument::setSessionVisible);
  connect(sessions_, &SessionsPanel::fixedToggled, document_, &ProjectDocument::setSessionFixed);
  connect(sessions_, &SessionsPanel::forceRtkToggled, document_,
          &ProjectDocument::setSessionForceRtk);
  connect(sessions_, &SessionsPanel::colorRequested, this, [this](int id) {
    const QColor chosen = QColorDialog::getColor(viewport_->sessionColorOf(uint16_t(id)), this,
                                                 tr("Colour of session %1").arg(id));
    if (chosen.isValid()) document_->setSessionColor(id, chosen.rgb() & 0xffffff);
  });
}

void MainWindow::createStatusBar() {
  status_text_ = new QLabel;
  texts_->set(status_text_, "text", QT_TR_NOOP("Ready"));
  progress_ = new QProgressBar;
  progress_->setObjectName(QStringLiteral("progress"));
  progress_->setRange(0, 1000);
  progress_->setMaximumWidth(220);
  progress_->setVisible(false);
  cancel_ = new QToolButton;
  cancel_->setObjectName(QStringLiteral("cancel"));
  texts_->set(cancel_, "text", QT_TR_NOOP("Cancel"));
  texts_->set(cancel_, "toolTip", QT_TR_NOOP("Cancel the running step; results so far are kept"));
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
    optimisation_->setBusy(true);
    logMessage(tr("%1 …").arg(title));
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
            optimisation_->setBusy(engine_->busy());
            if (cancelled)
              status_text_->setText(tr("%1: cancelled").arg(title)),
                  logMessage(tr("%1: cancelled; the previous results are kept").arg(title));
            else if (!error.isEmpty())
              logError(QStringLiteral("%1: %2").arg(title, error));
            else
              status_text_->setText(tr("%1: done").arg(title)),
                  logMessage(tr("%1: done").arg(title));
          });
}

void MainWindow::connectDocument() {
  connect(document_, &ProjectDocument::modifiedChanged, this, [this] { updateTitle(); });
  connect(document_, &ProjectDocument::changed, this,
          [this](ProjectChange change, pipeline::Stage, const QString& description) {
            logMessage(description);
            updateTitle();
            if (change == ProjectChange::Sessions) reopenFromDocument();
            if (change == ProjectChange::Display) refreshViewport();
            if (change == ProjectChange::Checkpoints) loadCheckpoints();
            sessions_->setProjectFlags(document_->project());
            const auto& exports = document_->project().export_settings;
            checkpoints_->setAccuracyClass(exports.class_rmse_v_m, exports.class_rmse_h_m);
          });
  connect(document_, &ProjectDocument::autosaved, this,
          [this](const QString& path) { logMessage(tr("autosaved to %1").arg(path)); });
  connect(pipeline_, &PipelineController::snapshotChanged, this, &MainWindow::onSnapshot);
  connect(pipeline_, &PipelineController::historyChanged, optimisation_,
          &OptimisationPanel::refreshHistory);
  connect(pipeline_, &PipelineController::failed, this, &MainWindow::logError);
}

void MainWindow::updateTitle() {
  const QString name = document_->path().isEmpty()
                           ? tr("untitled")
                           : QString::fromStdString(document_->project().name);
  setWindowTitle(tr("%1[*] — UAV-MapFusion").arg(name));
  setWindowModified(document_->isModified());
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
  // An autosave newer than the project: the last session ended without saving.
  bool recover = false;
  if (project::hasRecovery(path.toStdString())) {
    recover = !dialogsAllowed() ||
              QMessageBox::question(this, tr("Recover Unsaved Changes"),
                                    tr("%1 has unsaved changes from a session that did not end "
                                       "normally. Recover them?")
                                        .arg(QFileInfo(path).fileName())) == QMessageBox::Yes;
    if (!recover) project::discardRecovery(path.toStdString());
  }
  const QString source =
      recover ? QString::fromStdString(project::autosavePath(path.toStdString())) : path;
  auto workspace = std::make_shared<pipeline::Workspace>();
  auto loaded = std::make_shared<project::Project>();
  const bool started = engine_->start(
      tr("Opening %1").arg(QFileInfo(path).fileName()),
      [path, source, workspace, loaded](ProgressSink& progress) {
        auto project = project::loadProject(source.toStdString());
        if (!project) return QString::fromStdString(project.error().describe());
        *loaded = *project;
        auto opened = pipeline::openWorkspace(*project, path.toStdString(), {}, progress);
        if (!opened) return QString::fromStdString(opened.error().describe());
        *workspace = std::move(*opened);
        return QString();
      },
      [this, workspace, loaded, path, recover](const QString& error) {
        if (!error.isEmpty()) return;
        document_->reset(*loaded, path);
        if (recover) {
          document_->markModified();
          logMessage(tr("recovered the unsaved changes of %1").arg(path));
        }
        showWorkspace(workspace);
        addRecentProject(path);
      });
  if (!started) logError(tr("Busy: %1 is still running").arg(engine_->currentTitle()));
}

void MainWindow::newProject() {
  if (document_->isModified() && dialogsAllowed() &&
      QMessageBox::question(this, tr("New Project"),
                            tr("Discard the unsaved changes of the open project?")) !=
          QMessageBox::Yes)
    return;
  document_->reset(project::Project{}, QString());
  workspace_.reset();
  snapshot_.reset();
  pipeline_->setWorkspace(nullptr);
  sessions_->setSessions({});
  graph_panel_->setSnapshot(nullptr);
  loops_->setSnapshot(nullptr);
  overlap_->setSnapshot(nullptr);
  optimisation_->setSnapshot(nullptr);
  optimisation_->refreshParameters();
  optimisation_->refreshHistory();
  viewport_->setCloud({});
  viewport_->setOverlayLines({});
  updateTitle();
}

bool MainWindow::saveProject() {
  if (document_->path().isEmpty()) return saveProjectAs();
  return saveProjectAs(document_->path());
}

bool MainWindow::saveProjectAs(const QString& chosen) {
  QString path = chosen;
  if (path.isEmpty())
    path =
        QFileDialog::getSaveFileName(this, tr("Save Project"), QStringLiteral("project.umf.json"),
                                     tr("UAV-MapFusion projects (*.umf.json)"));
  if (path.isEmpty()) return false;
  QString error;
  if (!document_->save(path, &error)) {
    logError(tr("Could not save: %1").arg(error));
    return false;
  }
  logMessage(tr("saved %1").arg(path));
  addRecentProject(path);
  updateTitle();
  return true;
}

void MainWindow::addSessionsDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Add Session Folder"));
  if (!dir.isEmpty()) addSessionFolders({dir});
}

void MainWindow::addSessionFolders(const QStringList& folders) {
  document_->addSessions(folders);
}

void MainWindow::removeSelectedSession() {
  const int id = sessions_->sessionId(sessions_->currentRow());
  if (id < 0) {
    logError(tr("Select a session in the session table first"));
    return;
  }
  document_->removeSession(id);
}

void MainWindow::reopenFromDocument() {
  const auto project = std::make_shared<project::Project>(document_->project());
  const QString path = document_->path().isEmpty() ? untitledPath() : document_->path();
  QDir().mkpath(QFileInfo(path).absolutePath());
  auto workspace = std::make_shared<pipeline::Workspace>();
  const bool started = engine_->start(
      tr("Importing the sessions"),
      [project, path, workspace](ProgressSink& progress) {
        auto opened = pipeline::openWorkspace(*project, path.toStdString(), {}, progress);
        if (!opened) return QString::fromStdString(opened.error().describe());
        *workspace = std::move(*opened);
        return QString();
      },
      [this, workspace](const QString& error) {
        if (error.isEmpty()) showWorkspace(workspace);
      });
  if (!started)  // run it once the current job has ended
    QTimer::singleShot(500, this, &MainWindow::reopenFromDocument);
}

void MainWindow::showWorkspace(std::shared_ptr<pipeline::Workspace> workspace) {
  workspace_ = workspace;
  snapshot_.reset();
  for (const auto& e : workspace->errors) logError(QString::fromStdString(e));
  for (const auto& s : workspace->summaries)
    for (const auto& w : s.warnings) logMessage(tr("warning: %1").arg(QString::fromStdString(w)));
  sessions_->setSessions(workspace->summaries);
  sessions_->setProjectFlags(document_->project());
  const auto& exports = document_->project().export_settings;
  checkpoints_->setAccuracyClass(exports.class_rmse_v_m, exports.class_rmse_h_m);
  rtk_->setWorkspace(workspace);
  pipeline_->setWorkspace(workspace);
  loadCheckpoints();
  graph_panel_->setSnapshot(nullptr);
  checkpoints_->setSnapshot(nullptr);
  loops_->setSnapshot(nullptr);
  overlap_->setSnapshot(nullptr);
  optimisation_->setSnapshot(nullptr);
  optimisation_->refreshParameters();
  optimisation_->setBusy(engine_->busy());
  color_combo_->setCurrentIndex(color_combo_->findData(int(widgets::ColorMode::Session)));
  showCloud(workspace->preview, QString::fromStdString(workspace->project.name));
  viewport_->setColorMode(widgets::ColorMode::Session);
  viewport_->setView(widgets::ViewDirection::Iso);
  viewport_->setOverlayLines({});
  updateTitle();
}

void MainWindow::onSnapshot(std::shared_ptr<const RunSnapshot> snapshot) {
  snapshot_ = snapshot;
  graph_panel_->setSnapshot(snapshot);
  loops_->setSnapshot(snapshot);
  overlap_->setSnapshot(snapshot);
  checkpoints_->setSnapshot(snapshot);
  optimisation_->setSnapshot(snapshot);
  if (workspace_) sessions_->setRun(*snapshot, workspace_->poses_enu);
  for (const auto& w : snapshot->warnings)
    if (w.find("overlaps no other session") != std::string::npos)
      logMessage(tr("warning: %1").arg(QString::fromStdString(w)));
  if (snapshot->reached == pipeline::Stage::SceneGraph && snapshot->root_frame.scenes_refined > 0)
    logMessage(tr("root frame: the rigid placement bent onto %1 accepted loops in %2 scene(s) "
                  "(%3 s)")
                   .arg(snapshot->root_frame.loops_used)
                   .arg(snapshot->root_frame.scenes_refined)
                   .arg(snapshot->root_frame.seconds, 0, 'f', 2));
  logStageTimings(*snapshot);
  const auto& m = snapshot->metrics;
  logMessage(tr("%1: %2 loops accepted, %3 rejected, plane thickness %4 mm%5")
                 .arg(m.label)
                 .arg(m.loops_accepted)
                 .arg(m.loops_rejected)
                 .arg(std::isnan(m.thickness_m) ? 0.0 : m.thickness_m * 1000.0, 0, 'f', 1)
                 .arg(std::isnan(m.ate_m) ? QString() : tr(", ATE %1 m").arg(m.ate_m, 0, 'f', 3)));
  before_action_->setEnabled(!snapshot->cloud_before.empty());
  showing_before_ = false;
  {
    const QSignalBlocker block(before_action_);
    before_action_->setChecked(false);
  }
  refreshViewport();
}

void MainWindow::refreshViewport() {
  PointCloud source;
  if (snapshot_)
    source = showing_before_ && !snapshot_->cloud_before.empty() ? snapshot_->cloud_before
                                                                 : snapshot_->cloud;
  else if (workspace_)
    source = workspace_->preview;
  // Hidden sessions are left out; the user's colours replace the palette's.
  std::set<uint16_t> hidden;
  std::map<uint16_t, QColor> colors;
  for (const auto& s : document_->project().sessions) {
    if (!s.visible) hidden.insert(uint16_t(s.id));
    if (s.color) colors[uint16_t(s.id)] = QColor(QRgb(s.color));
  }
  viewport_->setSessionColors(colors);
  PointCloud shown;
  if (hidden.empty() || !source.hasSession()) {
    shown = std::move(source);
  } else {
    for (size_t i = 0; i < source.size(); ++i) {
      if (hidden.count(source.session_id[i])) continue;
      shown.points.push_back(source.points[i]);
      shown.session_id.push_back(source.session_id[i]);
      if (source.hasIntensity()) shown.intensity.push_back(source.intensity[i]);
      if (source.hasRgb()) shown.rgb.push_back(source.rgb[i]);
      if (source.hasTime()) shown.time_s.push_back(source.time_s[i]);
    }
  }
  const bool first = viewport_->pointCount() == 0;
  viewport_->setCloud(shown, first);
  if (snapshot_) setPerScanScalars(shown);
  applyColorMode();
  std::vector<widgets::Polyline> lines;
  if (snapshot_ && overlays_action_->isChecked())
    lines = runOverlayLines(*snapshot_, hidden, [this](uint16_t id) {
      return viewport_->sessionColorOf(id).lighter(140);
    });
  viewport_->setOverlayLines(lines);
  refreshCheckpointMarkers();
}

void MainWindow::refreshCheckpointMarkers() {
  std::vector<widgets::Marker> markers;
  const std::optional<eval::CheckpointReport>* report = nullptr;
  if (snapshot_)
    report = showing_before_ && !snapshot_->cloud_before.empty() ? &snapshot_->checkpoints_before
                                                                 : &snapshot_->checkpoints;
  if (report && *report && checkpoints_->markersShown()) markers = checkpointMarkers(**report);
  viewport_->setMarkers(markers);
}

void MainWindow::importCheckpointsDialog() {
  const QString base =
      document_->path().isEmpty() ? QDir::homePath() : QFileInfo(document_->path()).absolutePath();
  const QString path = QFileDialog::getOpenFileName(this, tr("Import Checkpoints"), base,
                                                    tr("Checkpoints (*.csv);;All files (*)"));
  if (!path.isEmpty()) importCheckpoints(path);
}

void MainWindow::importCheckpoints(const QString& path) {
  document_->setCheckpointsPath(QFileInfo(path).absoluteFilePath());
}

void MainWindow::loadCheckpoints() {
  const QString path = QString::fromStdString(document_->project().checkpoints_path);
  if (path.isEmpty()) {
    checkpoints_->setSource(QString(), 0, QString());
    pipeline_->setCheckpoints(nullptr);
    return;
  }
  auto points = io::readCheckpointsCsv(path.toStdString());
  if (!points) {
    const QString error = QString::fromStdString(points.error().describe());
    logError(tr("checkpoints: %1").arg(error));
    checkpoints_->setSource(path, 0, error);
    pipeline_->setCheckpoints(nullptr);
    return;
  }
  auto set = std::make_shared<CheckpointSet>();
  set->points = std::move(*points);
  set->file = path.toStdString();
  checkpoints_->setSource(path, set->points.size(), QString());
  logMessage(tr("%n checkpoint(s) from %1", nullptr, int(set->points.size())).arg(path));
  pipeline_->setCheckpoints(std::move(set));
}

QString MainWindow::sigmaField() {
  return tr("RTK sigma (m)");  // VTK's colour-bar font has no Greek
}

QString MainWindow::residualField() {
  return tr("RTK residual (m)");
}

// Per-point copies of per-scan figures (RTK σ, RTK residual), found by the point's session
// and scan time.
void MainWindow::setPerScanScalars(const PointCloud& cloud) {
  if (!cloud.hasTime() || !cloud.hasSession()) return;
  const auto& s = *snapshot_;
  std::map<uint16_t, size_t> index_of;
  for (size_t k = 0; k < s.session_ids.size(); ++k) index_of[uint16_t(s.session_ids[k])] = k;
  std::vector<float> sigma(cloud.size(), NAN), residual(cloud.size(), NAN);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto it = index_of.find(cloud.session_id[i]);
    if (it == index_of.end() || it->second >= s.poses.size()) continue;
    const auto& poses = s.poses[it->second];
    const auto scan = std::lower_bound(poses.begin(), poses.end(), cloud.time_s[i],
                                       [](const StampedPose& p, double t) { return p.t_s < t; });
    if (scan == poses.end()) continue;
    const size_t k = size_t(scan - poses.begin());
    if (it->second < s.rtk_sigma_m.size() && k < s.rtk_sigma_m[it->second].size())
      sigma[i] = s.rtk_sigma_m[it->second][k], residual[i] = s.rtk_residual_m[it->second][k];
  }
  viewport_->setScalarField(sigmaField(), sigma);
  viewport_->setScalarField(residualField(), residual);
}

void MainWindow::applyColorMode() {
  const auto mode = widgets::ColorMode(color_combo_->currentData().toInt());
  viewport_->setColorMode(mode, color_combo_->currentData(Qt::UserRole + 1).toString());
}

void MainWindow::showBefore(bool before) {
  showing_before_ = before;
  refreshViewport();
  if (snapshot_)
    status_text_->setText(before ? tr("Showing the map before: %1").arg(snapshot_->metrics.label)
                                 : tr("Showing the map after: %1").arg(snapshot_->metrics.label));
}

void MainWindow::showLoopSubmaps(int loop, bool after_icp) {
  const PointCloud cloud = pipeline_->loopSubmaps(size_t(loop), after_icp);
  if (cloud.empty()) {
    logError(tr("The loop's submaps are not available while a step runs"));
    return;
  }
  viewport_->setCloud(cloud);
  viewport_->setOverlayLines({});
  viewport_->setMarkers({});
  viewport_->setColorMode(widgets::ColorMode::Session);
  status_text_->setText(after_icp ? tr("Loop submaps after ICP (View → Show the Map to return)")
                                  : tr("Loop submaps before ICP (View → Show the Map to return)"));
}

void MainWindow::startManualLoopPick() {
  if (!snapshot_ || snapshot_->keyframes.empty() || engine_->busy()) {
    logMessage(tr("Manual loops need the scene graph's keyframes: run 1. Scene Graph first"));
    return;
  }
  pick_step_ = 1, pick_a_ = pick_b_ = -1;
  if (!overlays_action_->isChecked()) overlays_action_->setChecked(true);
  refreshViewport();
  status_text_->setText(
      tr("Manual loop: click the first keyframe on a trajectory "
         "(View → Show the Map cancels)"));
}

void MainWindow::cancelManualLoopPick() {
  pick_step_ = 0, pick_a_ = pick_b_ = -1;
  refreshViewport();
  status_text_->setText(tr("Manual loop cancelled"));
}

int MainWindow::keyframeAt(const QPoint& pos, double tolerance_px) const {
  if (!snapshot_) return -1;
  std::set<int> hidden;
  for (const auto& s : document_->project().sessions)
    if (!s.visible) hidden.insert(s.id);
  int best = -1;
  double best_px = tolerance_px;
  for (size_t k = 0; k < snapshot_->keyframes.size(); ++k) {
    const auto& kf = snapshot_->keyframes[k];
    if (hidden.count(snapshot_->session_ids[size_t(kf.session)])) continue;
    const double px = QLineF(viewport_->project(kf.position), QPointF(pos)).length();
    if (px <= best_px) best_px = px, best = int(k);
  }
  return best;
}

void MainWindow::onViewportClicked(const QPoint& pos) {
  if (pick_step_ != 1 && pick_step_ != 2) return;
  const int kf = keyframeAt(pos);
  if (kf < 0 || kf == pick_a_) {
    status_text_->setText(tr("Manual loop: no other keyframe there; click on a trajectory"));
    return;
  }
  const auto& s = *snapshot_;
  const auto name = [&](int k) {
    const auto& v = s.keyframes[size_t(k)];
    return sessionTime(s, v.session, v.t_s);
  };
  if (pick_step_ == 1) {
    pick_a_ = kf, pick_step_ = 2;
    viewport_->setMarkers({{s.keyframes[size_t(kf)].position, QColor(255, 255, 255), name(kf)}});
    status_text_->setText(tr("Manual loop: first keyframe %1; click the second").arg(name(kf)));
    return;
  }
  pick_b_ = kf, pick_step_ = 3;
  const PointCloud pair = pipeline_->keyframePairSubmaps(size_t(pick_a_), size_t(pick_b_));
  viewport_->setCloud(pair);
  viewport_->setOverlayLines({});
  viewport_->setMarkers({});
  viewport_->setColorMode(widgets::ColorMode::Session);
  viewport_->setView(widgets::ViewDirection::Iso);
  const QString text =
      tr("Manual loop %1 ↔ %2: the submaps before ICP").arg(name(pick_a_), name(kf));
  status_text_->setText(text);
  if (!dialogsAllowed()) return;  // tests confirm through confirmPickedLoop()
  const auto answer = QMessageBox::question(
      this, tr("Add Manual Loop"),
      tr("%1.\nAdd this loop? ICP verifies it from this placement.").arg(text));
  if (answer == QMessageBox::Yes)
    confirmPickedLoop();
  else
    cancelManualLoopPick();
}

bool MainWindow::confirmPickedLoop() {
  if (pick_step_ != 3 || pick_a_ < 0 || pick_b_ < 0) return false;
  const auto a = size_t(pick_a_), b = size_t(pick_b_);
  pick_step_ = 0;
  loops_->addManualLoop(a, b);
  refreshViewport();
  return true;
}

void MainWindow::drapeOverlap(const eval::PairOverlap& pair) {
  if (!snapshot_) return;
  refreshViewport();
  const auto& cloud = viewport_->cloud();
  const uint16_t a = uint16_t(snapshot_->session_ids[size_t(pair.session_a)]);
  const uint16_t b = uint16_t(snapshot_->session_ids[size_t(pair.session_b)]);
  std::vector<float> dz(cloud.size(), NAN);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.hasSession() && (cloud.session_id[i] == a || cloud.session_id[i] == b))
      dz[i] = pair.raster.sample(cloud.points[i].x(), cloud.points[i].y());
  const QString name = tr("height difference (m)");
  viewport_->setScalarField(name, dz,
                            std::make_pair(-OverlapPanel::kRangeM, OverlapPanel::kRangeM));
  viewport_->setColorMode(widgets::ColorMode::Scalar, name);
  status_text_->setText(tr("Draped: %1 − %2 height difference")
                            .arg(snapshot_->session_names[size_t(pair.session_a)],
                                 snapshot_->session_names[size_t(pair.session_b)]));
}

ClusterDialog* MainWindow::showClusterDialog() {
  if (!cluster_dialog_) {
    cluster_dialog_ = new ClusterDialog(document_, this);
    connect(cluster_dialog_, &ClusterDialog::completed, this, [this](const QString& folder) {
      logMessage(
          tr("the batch workflow is complete: map, poses and report.json in %1").arg(folder));
    });
    connect(cluster_dialog_, &ClusterDialog::loadRequested, this, [this] {
      logMessage(
          tr("loading the batch workflow's result: its scene graph from the project's "
             "cache, then the RTK, coarse and fine stages here"));
      pipeline_->runAgain(pipeline::Stage::Fine);
    });
  }
  cluster_dialog_->show();
  cluster_dialog_->raise();
  cluster_dialog_->refreshStatus();
  return cluster_dialog_;
}

ExportDialog* MainWindow::showExportDialog() {
  if (!export_dialog_) {
    export_dialog_ = new ExportDialog(document_, pipeline_, engine_, this);
    connect(export_dialog_, &ExportDialog::exported, this, [this](const QStringList& files) {
      for (const auto& f : files) logMessage(tr("exported %1").arg(f));
    });
  }
  const QString base =
      document_->path().isEmpty() ? QDir::homePath() : QFileInfo(document_->path()).absolutePath();
  export_dialog_->setFolder(base + QStringLiteral("/export"));
  export_dialog_->show();
  export_dialog_->raise();
  return export_dialog_;
}

void MainWindow::exportReportDialog() {
  const QString base =
      document_->path().isEmpty() ? QDir::homePath() : QFileInfo(document_->path()).absolutePath();
  const QString path = QFileDialog::getSaveFileName(this, tr("Export Accuracy Report"),
                                                    base + QStringLiteral("/accuracy-report.pdf"),
                                                    tr("PDF (*.pdf);;HTML (*.html)"));
  if (!path.isEmpty()) exportReport(path);
}

bool MainWindow::exportReport(const QString& path) {
  const std::string json = pipeline_->reportJson();
  if (json.empty()) {
    logMessage(tr("No accuracy report yet: run the pipeline first (or wait for it to finish)."));
    return false;
  }
  report::ReportOptions options;
  options.project = document_->project().name;
  options.generated = QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString();
  options.class_rmse_v_m = document_->project().export_settings.class_rmse_v_m;
  options.class_rmse_h_m = document_->project().export_settings.class_rmse_h_m;
  const auto html = report::accuracyReportHtml(json, options, pipeline_->reportFiguresJson());
  QString error;
  bool ok = false;
  if (!html) {
    error = QString::fromStdString(html.error().message);
  } else if (path.endsWith(QStringLiteral(".html"), Qt::CaseInsensitive)) {
    const auto written = writeFileAtomically(path.toStdString(), *html);
    ok = bool(written);
    if (!written) error = QString::fromStdString(written.error().describe());
  } else {
    ok = widgets::writeHtmlPdf(QString::fromStdString(*html), QString::fromStdString(options.title),
                               path, &error);
  }
  logMessage(ok ? tr("Accuracy report written to %1").arg(path)
                : tr("The accuracy report could not be written: %1").arg(error));
  return ok;
}

void MainWindow::showCloud(const PointCloud& cloud, const QString& title) {
  viewport_->setCloud(cloud);
  applyColorMode();
  logMessage(tr("Showing %1: %2 points").arg(title).arg(cloud.size()));
}

void MainWindow::logStageTimings(const RunSnapshot& snapshot) {
  // The step's own stage: the scene graph's sub-stages, or the fine iteration just run.
  StageTimings step;
  for (const auto& t : snapshot.stage_timings)
    if (pipeline::stageOfTiming(t) == snapshot.reached) step.push_back(t);
  if (snapshot.reached == pipeline::Stage::Fine && step.size() > 1)
    step.erase(step.begin(), step.end() - 1);
  if (step.empty()) return;
  QString table = QString::fromStdString(formatTimingTable(step));
  if (table.endsWith(QLatin1Char('\n'))) table.chop(1);
  logMessage(tr("stage timings:\n%1").arg(table));
}

void MainWindow::logMessage(const QString& text) {
  log_->appendPlainText(QStringLiteral("%1  %2").arg(
      QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss")), text));
}

void MainWindow::logError(const QString& text) {
  logMessage(tr("ERROR: %1").arg(text));
  status_text_->setText(text);
  if (dialogsAllowed()) QMessageBox::warning(this, tr("UAV-MapFusion"), text);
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
  if (r.session_id) {
    QString name;
    if (snapshot_)
      for (size_t s = 0; s < snapshot_->session_ids.size(); ++s)
        if (snapshot_->session_ids[s] == r.session_id) name = snapshot_->session_names[s];
    text += tr("<br>session %1 %2").arg(r.session_id).arg(name);
    if (snapshot_ && !std::isnan(r.time_s))
      for (size_t s = 0; s < snapshot_->session_ids.size(); ++s) {
        if (snapshot_->session_ids[s] != r.session_id || s >= snapshot_->poses.size()) continue;
        const auto& poses = snapshot_->poses[s];
        const auto scan =
            std::lower_bound(poses.begin(), poses.end(), r.time_s,
                             [](const StampedPose& p, double t) { return p.t_s < t; });
        if (scan != poses.end())
          text += tr("<br>scan %1 (t = %2 s)").arg(scan - poses.begin()).arg(r.time_s, 0, 'f', 2);
      }
  }
  for (const auto& [name, value] : r.scalars)
    text += QStringLiteral("<br>%1 %2").arg(name).arg(value);
  point_info_->setText(text);
  point_info_->setProperty("picked", true);
}

void MainWindow::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) retranslate();
  QMainWindow::changeEvent(event);
}

void MainWindow::retranslate() {
  texts_->retranslate();
  updateTitle();
  if (snapshot_) refreshViewport();  // the per-point fields are named in the language
  applyColorMode();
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
  if (document_->isModified()) {
    if (dialogsAllowed()) {
      const auto answer = QMessageBox::question(
          this, tr("Unsaved Changes"), tr("Save the changes to the project before closing?"),
          QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
      if (answer == QMessageBox::Cancel || (answer == QMessageBox::Save && !saveProject())) {
        event->ignore();
        return;
      }
    } else {
      document_->autosaveNow(nullptr);  // offered for recovery at the next open
    }
  }
  engine_->cancel();
  saveSettings();
  event->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

// Dropped folders become sessions; a dropped project file is opened.
void MainWindow::dropEvent(QDropEvent* event) {
  QStringList folders;
  for (const QUrl& url : event->mimeData()->urls()) {
    const QFileInfo info(url.toLocalFile());
    if (info.isDir())
      folders << info.absoluteFilePath();
    else if (info.suffix() == QLatin1String("json"))
      openProject(info.absoluteFilePath());
  }
  if (!folders.isEmpty()) addSessionFolders(folders);
  event->acceptProposedAction();
}

}  // namespace ui
}  // namespace umf
