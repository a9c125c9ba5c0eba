#pragma once
// Pipeline → Run on Cluster…: the saved project handed to the batch workflow (the CLI's
// `batch`, run as a child process so the GUI and the cluster run the same code): write the
// Slurm scripts, submit them, or run the steps here; the steps' status read from the cache
// every few seconds, and the delivered map, poses and report named when the merge is done.
// The cache is the hand-over: the project's `.umf-cache` unless another folder is chosen;
// "Load into Project" then runs the project here with the scene graph the workflow computed.
#include <QDialog>
#include <QProcess>
#include <QStringList>
#include <QTimer>

#include "widgets/retranslator.h"

class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace umf {
namespace ui {

class ProjectDocument;

class ClusterDialog : public QDialog {
  Q_OBJECT
 public:
  ClusterDialog(ProjectDocument* document, QWidget* parent = nullptr);
  void setOutputFolder(const QString& folder);
  void setParts(int parts);
  /// Starts `batch` with the engine (slurm: scripts only, or submitted; local: the steps
  /// here); false when the project is not saved or a run is still going.
  bool writeScripts();
  bool submit();
  bool runHere();
  /// Reads the steps' status now (also every few seconds while the dialog is open).
  void refreshStatus();
  bool busy() const { return batch_.state() != QProcess::NotRunning; }
  bool complete() const { return complete_; }
  QTableWidget* stepsTable() const { return steps_; }
  QString logText() const;
  /// The CLI the dialog runs: beside the GUI's executable ($UMF_CLI when set).
  static QString cliPath();

 Q_SIGNALS:
  void completed(const QString& output_folder);
  /// "Load into Project": run the project here on the workflow's cache (its scene graph).
  void loadRequested();

 protected:
  void changeEvent(QEvent* event) override;

 private:
  QStringList commonArguments() const;
  bool startBatch(const QStringList& engine_arguments);
  void showStatus(const QString& output);
  ProjectDocument* document_;
  QLineEdit* output_ = nullptr;
  QLineEdit* cache_ = nullptr;
  QSpinBox* parts_ = nullptr;
  QLineEdit* partition_ = nullptr;
  QLineEdit* account_ = nullptr;
  QTableWidget* steps_ = nullptr;
  QLabel* summary_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QPushButton* open_ = nullptr;
  QPushButton* load_ = nullptr;
  QProcess batch_, status_;
  QTimer poll_;
  bool complete_ = false;
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
