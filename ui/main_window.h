#pragma once
// The application shell: menus, toolbars, dockable panels, status bar with progress and
// cancel, persistent window state and recent projects. The project document (with its undo
// stack), the pipeline controller and the panels do the work; this class wires them.
#include <QMainWindow>
#include <QStringList>
#include <memory>

#include "common/point_cloud.h"

class QAction;
class QComboBox;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QToolBar;
class QToolButton;
class QUndoView;

namespace umf {
namespace eval {
struct PairOverlap;
}
namespace pipeline {
struct Workspace;
}
namespace widgets {
class PointCloudViewport;
class Retranslator;
struct PickResult;
}  // namespace widgets
}  // namespace umf

namespace umf {
namespace ui {

class CheckpointsPanel;
class EngineController;
class ClusterDialog;
class ExportDialog;
class LoopsPanel;
class OptimisationPanel;
class OverlapPanel;
class PipelineController;
class ProjectDocument;
class RtkPanel;
class SceneGraphPanel;
class SessionsPanel;
struct RunSnapshot;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  widgets::PointCloudViewport* viewport() const { return viewport_; }
  EngineController* engine() const { return engine_; }
  ProjectDocument* document() const { return document_; }
  PipelineController* pipeline() const { return pipeline_; }
  QStringList recentProjects() const;
  void addRecentProject(const QString& path);
  QString logText() const;
  std::shared_ptr<const pipeline::Workspace> workspace() const { return workspace_; }
  SessionsPanel* sessionsPanel() const { return sessions_; }
  RtkPanel* rtkPanel() const { return rtk_; }
  SceneGraphPanel* sceneGraphPanel() const { return graph_panel_; }
  LoopsPanel* loopsPanel() const { return loops_; }
  OptimisationPanel* optimisationPanel() const { return optimisation_; }
  OverlapPanel* overlapPanel() const { return overlap_; }
  CheckpointsPanel* checkpointsPanel() const { return checkpoints_; }
  QUndoView* undoView() const { return undo_view_; }
  /// Sizes and places the window and its docks for a screen whose available area is
  /// `available` (a first start without saved geometry uses the window's screen).
  void fitToScreen(const QRect& available);
  /// Where the demo project is simulated and kept.
  static QString demoFolder();

 public Q_SLOTS:
  /// Opens the built-in demo project (simulated on first use, then cached) on the worker.
  void loadDemo();
  /// Opens a project file on the worker thread (offering its autosave when one is newer).
  void openProject(const QString& path);
  void openProjectDialog();
  /// Manual loop by picking: the next two clicks on trajectories in the viewport choose the
  /// keyframes; their submaps are then shown before ICP until confirmed or cancelled.
  void startManualLoopPick();
  /// Adds the picked pair as a manual loop (false unless two keyframes are picked).
  bool confirmPickedLoop();
  void cancelManualLoopPick();
  /// 0: not picking, 1: waiting for the first keyframe, 2: for the second, 3: confirm.
  int manualLoopPickStep() const { return pick_step_; }
  std::pair<int, int> pickedKeyframes() const { return {pick_a_, pick_b_}; }
  /// The keyframe whose current position is drawn nearest `widget_pos` within `tolerance_px`
  /// (visible sessions only), or -1.
  int keyframeAt(const QPoint& widget_pos, double tolerance_px = 20.0) const;
  /// Makes `path` (a checkpoint CSV) the project's checkpoints, as an undoable decision.
  void importCheckpoints(const QString& path);
  void importCheckpointsDialog();
  void newProject();
  bool saveProject();
  bool saveProjectAs(const QString& path = {});
  void addSessionsDialog();
  void addSessionFolders(const QStringList& folders);
  void removeSelectedSession();
  /// The export dialog (non-modal; the returned pointer lives until the window closes).
  ExportDialog* showExportDialog();
  /// Pipeline → Run on Cluster…: the saved project as a batch workflow (Slurm or here).
  ClusterDialog* showClusterDialog();
  /// The accuracy report of the current run as PDF or HTML (by the extension); false with a
  /// message in the log when there is no run yet or the file cannot be written.
  bool exportReport(const QString& path);
  void showCloud(const umf::PointCloud& cloud, const QString& title);
  /// Shows the map before the last step (true) or after it.
  void showBefore(bool before);
  void showLoopSubmaps(int loop, bool after_icp);
  void drapeOverlap(const umf::eval::PairOverlap& pair);
  void logMessage(const QString& text);
  /// The timing table of the stage a snapshot's step ran (the CLI prints the same).
  void logStageTimings(const RunSnapshot& snapshot);
  void logError(const QString& text);
  void showAbout();
  void showPreferences();

 protected:
  void changeEvent(QEvent* event) override;
  void closeEvent(QCloseEvent* event) override;
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;

 private:
  /// A menu-bar menu / a menu entry whose text follows the language (QT_TR_NOOP sources).
  QMenu* menu(const char* source);
  template <class Slot>
  QAction* menuAction(QMenu* menu, const char* source, Slot slot);
  void createActions();
  void createUndoActions(QMenu* edit);
  void createColourCombo(QToolBar* toolbar);
  /// Every text again in the language just installed (menus, docks, panels follow by their
  /// own LanguageChange events).
  void retranslate();
  void exportReportDialog();
  void createDocks();
  void createStatusBar();
  void connectDocument();
  void restoreSettings();
  void saveSettings() const;
  void updateRecentMenu();
  void updateTitle();
  void onPointPicked(const widgets::PickResult& result);
  void showWorkspace(std::shared_ptr<pipeline::Workspace> workspace);
  /// Re-imports the document's sessions (after sessions were added, removed, or undone).
  void reopenFromDocument();
  void onSnapshot(std::shared_ptr<const RunSnapshot> snapshot);
  /// The snapshot's (or the "before" state's) map with hidden sessions left out, and overlays.
  void refreshViewport();
  void setPerScanScalars(const PointCloud& cloud);
  /// Reads the project's checkpoint file and hands it to the pipeline (errors to the log).
  void loadCheckpoints();
  /// The checkpoints of the shown state as coloured viewport markers (when enabled).
  void refreshCheckpointMarkers();
  void onViewportClicked(const QPoint& widget_pos);
  void applyColorMode();
  /// Names of the per-point scalar fields of the RTK colour modes (the colour bar's title).
  static QString sigmaField();
  static QString residualField();
  QDockWidget* addDock(QWidget* widget, const char* title, const QString& name,
                       Qt::DockWidgetArea area);

  std::unique_ptr<widgets::Retranslator> texts_;
  widgets::PointCloudViewport* viewport_ = nullptr;
  EngineController* engine_ = nullptr;
  ProjectDocument* document_ = nullptr;
  PipelineController* pipeline_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QLabel* point_info_ = nullptr;
  QLabel* status_text_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QToolButton* cancel_ = nullptr;
  QComboBox* color_combo_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QMenu* view_menu_ = nullptr;
  QAction* edl_action_ = nullptr;
  QAction* before_action_ = nullptr;
  QAction* overlays_action_ = nullptr;
  SessionsPanel* sessions_ = nullptr;
  RtkPanel* rtk_ = nullptr;
  SceneGraphPanel* graph_panel_ = nullptr;
  LoopsPanel* loops_ = nullptr;
  OptimisationPanel* optimisation_ = nullptr;
  OverlapPanel* overlap_ = nullptr;
  CheckpointsPanel* checkpoints_ = nullptr;
  QUndoView* undo_view_ = nullptr;
  ExportDialog* export_dialog_ = nullptr;
  ClusterDialog* cluster_dialog_ = nullptr;
  std::shared_ptr<const pipeline::Workspace> workspace_;
  std::shared_ptr<const RunSnapshot> snapshot_;
  bool showing_before_ = false;
  int pick_step_ = 0;
  int pick_a_ = -1, pick_b_ = -1;
};

}  // namespace ui
}  // namespace umf
