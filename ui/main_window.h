#pragma once
// The application shell: menus, toolbar, dockable panels, status bar with progress and
// cancel, persistent window state and recent projects. Panels and controllers do the work;
// this class only wires them.
#include <QMainWindow>
#include <QStringList>

#include "common/point_cloud.h"

class QAction;
class QComboBox;
class QLabel;
class QMenu;
class QPlainTextEdit;
class QProgressBar;
class QToolButton;

namespace umf {
namespace widgets {
class PointCloudViewport;
struct PickResult;
}  // namespace widgets
}  // namespace umf

namespace umf {
namespace ui {

class EngineController;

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

 public Q_SLOTS:
  /// Generates the built-in demo scene on the worker thread and shows it.
  void loadDemo();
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
};

}  // namespace ui
}  // namespace umf
