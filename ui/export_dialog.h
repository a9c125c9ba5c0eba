#pragma once
// The export dialog: formats (LAS 1.4, PLY), CRS (UTM zone chosen automatically, or the local
// ENU frame), merged or one file per session, trajectories, output folder; a progress bar
// while the worker writes, and the list of files written. The settings are saved in the
// project (an undoable decision).
#include <QDialog>

#include "project/project.h"
#include "widgets/retranslator.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

namespace umf {
namespace ui {

class EngineController;
class PipelineController;
class ProjectDocument;
struct ExportOutcome;

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  ExportDialog(ProjectDocument* document, PipelineController* controller, EngineController* engine,
               QWidget* parent = nullptr);
  project::ExportSettings settings() const;
  void setFolder(const QString& folder);
  /// Saves the settings in the project and starts the export; false when it could not start.
  bool startExport();
  QString resultText() const;
  QProgressBar* progressBar() const { return progress_; }

 Q_SIGNALS:
  void exported(const QStringList& files);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void onFinished(const ExportOutcome& outcome);
  ProjectDocument* document_;
  PipelineController* controller_;
  QCheckBox* las_ = nullptr;
  QCheckBox* ply_ = nullptr;
  QComboBox* crs_ = nullptr;
  QCheckBox* per_session_ = nullptr;
  QCheckBox* trajectories_ = nullptr;
  QLineEdit* folder_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* result_ = nullptr;
  QPushButton* export_ = nullptr;
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
