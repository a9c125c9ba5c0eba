#include "ui/checkpoints_panel.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace umf {
namespace ui {
namespace {

QString signedMetres(double value) {
  return QStringLiteral("%1%2").arg(value >= 0.0 ? "+" : "").arg(value, 0, 'f', 3);
}

QString kindName(io::CheckpointKind kind) {
  return kind == io::CheckpointKind::Corner ? CheckpointsPanel::tr("roof corner")
                                            : CheckpointsPanel::tr("ground");
}

}  // namespace

QColor CheckpointsPanel::dzColor(double dz_m) {
  const double t = std::clamp(dz_m / kRangeM, -1.0, 1.0);
  const int fade = int(std::lround(255.0 * (1.0 - std::abs(t))));
  return t < 0.0 ? QColor(fade, fade, 255) : QColor(255, fade, fade);
}

std::vector<widgets::Marker> checkpointMarkers(const eval::CheckpointReport& report) {
  std::vector<widgets::Marker> markers;
  for (const auto& c : report.residuals) {
    const QString id = QString::fromStdString(c.id);
    markers.push_back({c.enu.cast<float>(),
                       c.covered ? CheckpointsPanel::dzColor(c.dz_m) : QColor(150, 150, 150),
                       c.covered ? QStringLiteral("%1 %2").arg(id, signedMetres(c.dz_m)) : id});
  }
  return markers;
}

QString checkpointFiguresText(const eval::AccuracyFigures& f) {
  QStringList parts;
  if (f.count_v > 0)
    parts << CheckpointsPanel::tr("RMSE_V %1 m over %2 (mean dz %3 m)")
                 .arg(f.rmse_v_m, 0, 'f', 3)
                 .arg(f.count_v)
                 .arg(signedMetres(f.mean_dz_m));
  else
    parts << CheckpointsPanel::tr("RMSE_V not assessed");
  if (f.count_h > 0)
    parts << CheckpointsPanel::tr("RMSE_H %1 m over %2").arg(f.rmse_h_m, 0, 'f', 3).arg(f.count_h);
  else
    parts << CheckpointsPanel::tr("RMSE_H not assessed (no roof corner resolved)");
  if (f.rmse_3d_m > 0.0) parts << CheckpointsPanel::tr("RMSE_3D %1 m").arg(f.rmse_3d_m, 0, 'f', 3);
  return parts.join(QStringLiteral(" · "));
}

CheckpointsPanel::CheckpointsPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("checkpointsPanel"));
  import_ = new QPushButton;
  import_->setObjectName(QStringLiteral("importCheckpoints"));
  texts_.set(import_, "text", QT_TR_NOOP("Import Checkpoints…"));
  texts_.set(import_, "toolTip",
             QT_TR_NOOP("A CSV of surveyed checkpoints: id, E, N, h (UTM) or id, lat, lon, h "
                        "(EPSG:4979), with a '# crs:' line"));
  markers_ = new QCheckBox;
  texts_.set(markers_, "text", QT_TR_NOOP("Show in viewport"));
  markers_->setObjectName(QStringLiteral("checkpointMarkers"));
  markers_->setChecked(true);
  source_ = new QLabel;
  source_->setObjectName(QStringLiteral("checkpointSource"));
  source_->setWordWrap(true);
  summary_ = new QLabel;
  summary_->setObjectName(QStringLiteral("checkpointSummary"));
  summary_->setWordWrap(true);
  summary_->setTextFormat(Qt::RichText);
  table_ = new QTableWidget(0, ColumnCount);
  table_->setObjectName(QStringLiteral("checkpointTable"));
  texts_.add(table_, [this] {
    table_->setHorizontalHeaderLabels({tr("Id"), tr("Kind"), tr("Points"), tr("dz (m)"),
                                       tr("dz before (m)"), tr("dE (m)"), tr("dN (m)"),
                                       tr("σ_v (m)")});
  });
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->setVisible(false);
  auto* legend = new QLabel;
  texts_.add(legend, [legend] {
    legend->setText(tr("dz = map surface − checkpoint height; blue: map below · white: on it · "
                       "red: above (±%1 m)")
                        .arg(kRangeM, 0, 'f', 2));
  });
  legend->setWordWrap(true);
  legend->setEnabled(false);
  auto class_box = [this](const char* tip) {
    auto* box = new QDoubleSpinBox;
    box->setRange(0.0, 100.0);  // cm; 0: no class chosen
    box->setDecimals(1);
    box->setSingleStep(0.5);
    box->setSuffix(QStringLiteral(" cm"));
    box->setSpecialValueText(QStringLiteral("—"));
    texts_.set(box, "toolTip", tip);
    connect(box, &QDoubleSpinBox::editingFinished, this, [this] {
      Q_EMIT accuracyClassChanged(class_v_->value() / 100.0, class_h_->value() / 100.0);
    });
    return box;
  };
  class_v_ =
      class_box(QT_TR_NOOP("The accuracy class tested: the largest RMSE_V the map may "
                           "have (ASPRS Edition 2); — : none"));
  class_v_->setObjectName(QStringLiteral("accuracyClassV"));
  class_h_ =
      class_box(QT_TR_NOOP("The accuracy class tested: the largest RMSE_H the map may "
                           "have; — : none"));
  class_h_->setObjectName(QStringLiteral("accuracyClassH"));
  auto* class_label = new QLabel;
  texts_.set(class_label, "text", QT_TR_NOOP("Class RMSE_V ≤"));
  auto* class_h_label = new QLabel;
  texts_.set(class_h_label, "text", QT_TR_NOOP("RMSE_H ≤"));
  auto* top = new QHBoxLayout;
  top->addWidget(import_);
  top->addWidget(markers_);
  top->addWidget(source_, 1);
  top->addWidget(class_label);
  top->addWidget(class_v_);
  top->addWidget(class_h_label);
  top->addWidget(class_h_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(top);
  layout->addWidget(summary_);
  layout->addWidget(table_, 1);
  layout->addWidget(legend);
  connect(import_, &QPushButton::clicked, this, &CheckpointsPanel::importRequested);
  connect(markers_, &QCheckBox::toggled, this, &CheckpointsPanel::markersToggled);
  showSource();
}

void CheckpointsPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    texts_.retranslate();
    showSource();
    refill();
  }
  QWidget::changeEvent(event);
}

void CheckpointsPanel::setAccuracyClass(double rmse_v_m, double rmse_h_m) {
  const QSignalBlocker block_v(class_v_), block_h(class_h_);
  class_v_->setValue(100.0 * rmse_v_m);
  class_h_->setValue(100.0 * rmse_h_m);
  refill();
}

// "meets the 5.0 cm class" per component with a class chosen and a figure to test.
QString CheckpointsPanel::verdictText() const {
  if (!snapshot_ || !snapshot_->checkpoints) return {};
  const auto& f = snapshot_->checkpoints->figures;
  QStringList parts;
  auto test = [&](const QString& name, double rmse, size_t count, double class_cm) {
    if (class_cm <= 0.0 || count == 0) return;
    const QString limit = QString::number(class_cm, 'f', 1);
    parts << (100.0 * rmse <= class_cm ? tr("%1 meets the %2 cm class").arg(name, limit)
                                       : tr("%1 does not meet the %2 cm class").arg(name, limit));
  };
  test(QStringLiteral("RMSE_V"), f.rmse_v_m, f.count_v, class_v_->value());
  test(QStringLiteral("RMSE_H"), f.rmse_h_m, f.count_h, class_h_->value());
  return parts.join(QStringLiteral(" · "));
}

bool CheckpointsPanel::markersShown() const {
  return markers_->isChecked();
}

void CheckpointsPanel::setSource(const QString& path, size_t count, const QString& error) {
  source_path_ = path, source_count_ = count, source_error_ = error;
  showSource();
}

void CheckpointsPanel::showSource() {
  const QString& path = source_path_;
  const QString& error = source_error_;
  const int count = int(source_count_);
  if (path.isEmpty())
    source_->setText(tr("No checkpoints in the project."));
  else if (!error.isEmpty())
    source_->setText(tr("<b>%1</b> could not be read: %2").arg(QFileInfo(path).fileName(), error));
  else
    source_->setText(
        tr("%n checkpoint(s) from %1", nullptr, count).arg(QFileInfo(path).fileName()));
  source_->setToolTip(path);
}

void CheckpointsPanel::setSnapshot(std::shared_ptr<const RunSnapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  refill();
}

void CheckpointsPanel::refill() {
  table_->setRowCount(0);
  summary_->clear();
  if (!snapshot_) return;
  if (!snapshot_->checkpoints) {
    summary_->setText(snapshot_->checkpoint_error.toHtmlEscaped());
    return;
  }
  const auto& report = *snapshot_->checkpoints;
  QString text = QStringLiteral("<b>%1</b>").arg(checkpointFiguresText(report.figures));
  if (const QString verdict = verdictText(); !verdict.isEmpty())
    text += QStringLiteral(" — ") + verdict;
  if (snapshot_->checkpoints_before)
    text += QStringLiteral("<br>") +
            tr("before the last step: %1")
                .arg(checkpointFiguresText(snapshot_->checkpoints_before->figures));
  for (const auto& w : report.warnings)
    text += QStringLiteral("<br><span style='color:#c0392b'>%1</span>")
                .arg(QString::fromStdString(w.message).toHtmlEscaped());
  summary_->setText(text);
  const auto* before =
      snapshot_->checkpoints_before ? &snapshot_->checkpoints_before->residuals : nullptr;
  for (size_t i = 0; i < report.residuals.size(); ++i) {
    const auto& c = report.residuals[i];
    const int row = table_->rowCount();
    table_->insertRow(row);
    auto set = [&](int column, const QString& value) {
      table_->setItem(row, column, new QTableWidgetItem(value));
    };
    set(Id, QString::fromStdString(c.id));
    set(Kind, kindName(c.kind));
    set(Points, QString::number(c.points));
    set(Dz, c.covered ? signedMetres(c.dz_m) : tr("not covered"));
    if (c.covered) {  // half strength, so that the text stays readable
      const QColor full = dzColor(c.dz_m);
      table_->item(row, Dz)->setBackground(
          QColor((full.red() + 255) / 2, (full.green() + 255) / 2, (full.blue() + 255) / 2));
    }
    const bool had_before =
        before && i < before->size() && (*before)[i].id == c.id && (*before)[i].covered;
    set(DzBefore, had_before ? signedMetres((*before)[i].dz_m) : QStringLiteral("—"));
    set(DEast, c.horizontal ? signedMetres(c.dxy.x()) : QStringLiteral("—"));
    set(DNorth, c.horizontal ? signedMetres(c.dxy.y()) : QStringLiteral("—"));
    set(SigmaV, QString::number(c.sigma_v_m, 'f', 3));
  }
  table_->resizeColumnsToContents();
}

}  // namespace ui
}  // namespace umf
