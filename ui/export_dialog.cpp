#include "ui/export_dialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QEvent>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QToolButton>

#include "ui/engine_controller.h"
#include "ui/pipeline_controller.h"
#include "ui/project_document.h"

namespace umf {
namespace ui {

ExportDialog::ExportDialog(ProjectDocument* document, PipelineController* controller,
                           EngineController* engine, QWidget* parent)
    : QDialog(parent), document_(document), controller_(controller) {
  setObjectName(QStringLiteral("exportDialog"));
  texts_.set(this, "windowTitle", QT_TR_NOOP("Export Map and Trajectories"));
  const auto& current = document_->project().export_settings;
  auto check_box = [this](const char* text) {
    auto* box = new QCheckBox;
    texts_.set(box, "text", text);
    return box;
  };
  las_ = check_box(QT_TR_NOOP("LAS 1.4 (point format 7: intensity, RGB, GPS time, session id)"));
  ply_ = check_box(QT_TR_NOOP("PLY (binary, same attributes)"));
  las_->setChecked(current.las), ply_->setChecked(current.ply);
  crs_ = new QComboBox;
  crs_->addItem(QString(), QStringLiteral("utm"));
  crs_->addItem(QString(), QStringLiteral("enu"));
  texts_.add(crs_, [this] {
    crs_->setItemText(0, tr("UTM (zone chosen from the project origin)"));
    crs_->setItemText(1, tr("Local ENU (the project origin)"));
  });
  crs_->setCurrentIndex(current.crs == "enu" ? 1 : 0);
  texts_.set(crs_, "toolTip", QT_TR_NOOP("Sessions without RTK are always written in local ENU"));
  per_session_ = check_box(QT_TR_NOOP("One file per session"));
  per_session_->setChecked(current.per_session);
  trajectories_ = check_box(QT_TR_NOOP("Trajectories (TUM and CSV with latitude / longitude)"));
  trajectories_->setChecked(current.trajectories);
  folder_ = new QLineEdit;
  folder_->setObjectName(QStringLiteral("exportFolder"));
  auto* browse = new QToolButton;
  browse->setText(QStringLiteral("…"));
  connect(browse, &QToolButton::clicked, this, [this] {
    const QString dir =
        QFileDialog::getExistingDirectory(this, tr("Export Folder"), folder_->text());
    if (!dir.isEmpty()) folder_->setText(dir);
  });
  auto* folder_row = new QHBoxLayout;
  folder_row->addWidget(folder_, 1);
  folder_row->addWidget(browse);
  progress_ = new QProgressBar;
  progress_->setRange(0, 1000);
  progress_->setValue(0);
  result_ = new QLabel;
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  export_ = buttons->addButton(QString(), QDialogButtonBox::ActionRole);
  texts_.set(export_, "text", QT_TR_NOOP("Export"));
  export_->setObjectName(QStringLiteral("startExport"));
  connect(export_, &QPushButton::clicked, this, &ExportDialog::startExport);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* form = new QFormLayout(this);
  auto row_label = [this](const char* text) {
    auto* label = new QLabel;
    texts_.set(label, "text", text);
    return label;
  };
  form->addRow(row_label(QT_TR_NOOP("Formats")), las_);
  form->addRow(QString(), ply_);
  form->addRow(row_label(QT_TR_NOOP("Coordinates")), crs_);
  form->addRow(row_label(QT_TR_NOOP("Files")), per_session_);
  form->addRow(QString(), trajectories_);
  form->addRow(row_label(QT_TR_NOOP("Folder")), folder_row);
  form->addRow(progress_);
  form->addRow(result_);
  form->addRow(buttons);
  connect(engine, &EngineController::progress, this, [this](double f, const QString& message) {
    progress_->setValue(int(f * 1000));
    result_->setText(message);
  });
  connect(engine, &EngineController::finished, this,
          [this](const QString&, const QString& error, bool cancelled) {
            export_->setEnabled(true);
            if (cancelled)
              result_->setText(tr("Export cancelled"));
            else if (!error.isEmpty())
              result_->setText(tr("Export failed: %1").arg(error));
          });
}

void ExportDialog::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) texts_.retranslate();
  QDialog::changeEvent(event);
}

project::ExportSettings ExportDialog::settings() const {
  project::ExportSettings s = document_->project().export_settings;  // keeps the report's class
  s.las = las_->isChecked(), s.ply = ply_->isChecked();
  s.crs = crs_->currentData().toString().toStdString();
  s.per_session = per_session_->isChecked();
  s.trajectories = trajectories_->isChecked();
  return s;
}

void ExportDialog::setFolder(const QString& folder) {
  folder_->setText(folder);
}

QString ExportDialog::resultText() const {
  return result_->text();
}

bool ExportDialog::startExport() {
  const auto s = settings();
  if (folder_->text().isEmpty()) {
    result_->setText(tr("Choose a folder first"));
    return false;
  }
  if (!s.las && !s.ply && !s.trajectories) {
    result_->setText(tr("Nothing to export: choose a format"));
    return false;
  }
  const auto& old = document_->project().export_settings;
  if (old.las != s.las || old.ply != s.ply || old.crs != s.crs ||
      old.per_session != s.per_session || old.trajectories != s.trajectories)
    document_->setExportSettings(s);
  const bool started = controller_->exportDeliverables(
      s, folder_->text(), [this](const ExportOutcome& outcome) { onFinished(outcome); });
  if (!started) {
    result_->setText(tr("Busy, or nothing computed yet: run the stages first"));
    return false;
  }
  export_->setEnabled(false);
  progress_->setValue(0);
  return true;
}

void ExportDialog::onFinished(const ExportOutcome& outcome) {
  progress_->setValue(1000);
  result_->setText(
      tr("Wrote %n file(s), %1 points, CRS %2:\n%3", nullptr, int(outcome.files.size()))
          .arg(outcome.points)
          .arg(outcome.crs, outcome.files.join('\n')) +
      (outcome.warnings.isEmpty() ? QString()
                                  : QStringLiteral("\n\n") + outcome.warnings.join('\n')));
  Q_EMIT exported(outcome.files);
}

}  // namespace ui
}  // namespace umf
