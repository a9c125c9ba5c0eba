#pragma once
// The application shell: menus, toolbar, dockable panels, status bar with progress and
// cancel, persistent window state and recent projects. Panels and controllers do the work;
// this class only wires them.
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
class QToolButton;

namespace umf {
namespace pipeline {
struct Workspace;
}
namespace widgets {
class PointCloudViewport;
struct PickResult;
}  // namespace widgets
}  // namespace umf

namespace umf {
namespace ui {

class EngineController;
class RtkPanel;
class SessionsPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  widgets::PointCloudViewport* viewport() const { return viewport_; }
  EngineController* engine() const { return engine_; }
  QStringList recentProjects() const;
  void addRecentProject(const QString& path);
  QString logText() const;
  std::shared_ptr<const pipeline::Workspace> workspace() const { return workspace_; }
  SessionsPanel* sessionsPanel() const { return sessions_; }
  RtkPanel* rtkPanel() const { return rtk_; }
  /// Where the demo project is simulated and kept.
  static QString demoFolder();

 public Q_SLOTS:
  /// Opens the built-in demo project (simulated on first use, then cached) on the worker.
  void loadDemo();
  /// Opens a project file on the worker thread: sessions, RTK alignment, preview cloud.
  void openProject(const QString& path);
  void openProjectDialog();
  void showCloud(const umf::PointCloud& cloud, const QString& title);
  void logMessage(const QString& text);
  void logError(const QString& text);
  void showAbout();
  void showPreferences();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void createActions();
  void createMenus();
  void createDocks();
  void createStatusBar();
  void restoreSettings();
  void saveSettings() const;
  void updateRecentMenu();
  void onPointPicked(const widgets::PickResult& result);
  void showWorkspace(std::shared_ptr<pipeline::Workspace> workspace);

  widgets::PointCloudViewport* viewport_ = nullptr;
  EngineController* engine_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QLabel* point_info_ = nullptr;
  QLabel* status_text_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QToolButton* cancel_ = nullptr;
  QComboBox* color_combo_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QMenu* view_menu_ = nullptr;
  QAction* edl_action_ = nullptr;
  SessionsPanel* sessions_ = nullptr;
  RtkPanel* rtk_ = nullptr;
  std::shared_ptr<const pipeline::Workspace> workspace_;
};

}  // namespace ui
}  // namespace umf
