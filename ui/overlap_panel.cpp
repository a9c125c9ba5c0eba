#include "ui/overlap_panel.h"

#include <QComboBox>
#include <QEvent>
#include <QFile>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QMessageBox>
#include <QPixmap>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>

namespace umf {
namespace ui {

OverlapPanel::OverlapPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("overlapPanel"));
  when_ = new QComboBox;
  when_->setObjectName(QStringLiteral("overlapWhen"));
  when_->addItems({QString(), QString(), QString()});
  texts_.add(when_, [this] {
    const QStringList names = {tr("After the last step"), tr("Before the last step"),
                               tr("Before optimisation (RTK georeference)")};
    for (int i = 0; i < names.size(); ++i) when_->setItemText(i, names[i]);
  });
  pairs_ = new QTableWidget;
  pairs_->setObjectName(QStringLiteral("overlapPairs"));
  pairs_->setColumnCount(8);
  texts_.add(pairs_, [this] {
    pairs_->setHorizontalHeaderLabels({tr("Sessions"), tr("Overlap (m²)"), tr("Plane pairs"),
                                       tr("Separation mean (m)"), tr("Separation 95 % (m)"),
                                       tr("dz mean (m)"), tr("|dz| 95 % (m)"), tr("Flagged")});
  });
  pairs_->setSelectionBehavior(QAbstractItemView::SelectRows);
  pairs_->setSelectionMode(QAbstractItemView::SingleSelection);
  pairs_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  pairs_->verticalHeader()->setVisible(false);
  flagged_ = new QTableWidget;
  flagged_->setObjectName(QStringLiteral("overlapFlagged"));
  flagged_->setColumnCount(4);
  texts_.add(flagged_, [this] {
    flagged_->setHorizontalHeaderLabels(
        {tr("Area (m²)"), tr("Centre E, N (m)"), tr("Mean dz (m)"), tr("Max |dz| (m)")});
  });
  flagged_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  flagged_->verticalHeader()->setVisible(false);
  raster_ = new QLabel;
  raster_->setObjectName(QStringLiteral("overlapRaster"));
  raster_->setMinimumSize(240, 240);
  raster_->setAlignment(Qt::AlignCenter);
  texts_.add(raster_, [this] {
    if (raster_->pixmap().isNull()) raster_->setText(tr("Select a session pair"));
  });
  legend_ = new QLabel;
  texts_.add(legend_, [this] {
    legend_->setText(
        tr("blue: first session lower · white: equal · red: higher (±%1 m)").arg(kRangeM));
  });
  drape_ = new QPushButton;
  texts_.set(drape_, "text", QT_TR_NOOP("Drape in Viewport"));
  texts_.set(drape_, "toolTip", QT_TR_NOOP("Colour the map by this pair's height difference"));
  csv_ = new QPushButton;
  texts_.set(csv_, "text", QT_TR_NOOP("Export CSV…"));
  auto* top = new QHBoxLayout;
  top->addWidget(when_);
  top->addStretch();
  top->addWidget(drape_);
  top->addWidget(csv_);
  auto* right = new QWidget;
  auto* right_layout = new QVBoxLayout(right);
  right_layout->setContentsMargins(0, 0, 0, 0);
  right_layout->addWidget(raster_, 1);
  right_layout->addWidget(legend_);
  right_layout->addWidget(flagged_, 1);
  auto* split = new QSplitter;
  split->addWidget(pairs_);
  split->addWidget(right);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(top);
  layout->addWidget(split, 1);
  connect(when_, &QComboBox::currentIndexChanged, this, [this](int i) { showWhen(When(i)); });
  connect(pairs_, &QTableWidget::itemSelectionChanged, this,
          [this] { selectPair(pairs_->currentRow()); });
  connect(drape_, &QPushButton::clicked, this, [this] {
    const auto* list = shown();
    const int row = pairs_->currentRow();
    if (list && row >= 0 && row < int(list->size())) Q_EMIT drapeRequested((*list)[size_t(row)]);
  });
  connect(csv_, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export Overlap QA"), QStringLiteral("overlap_qa.csv"), tr("CSV files (*.csv)"));
    QString error;
    if (!path.isEmpty() && !exportCsv(path, &error))
      QMessageBox::warning(this, tr("Export Overlap QA"), error);
  });
}

void OverlapPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) texts_.retranslate();
  QWidget::changeEvent(event);
}

const std::vector<eval::PairOverlap>* OverlapPanel::shown() const {
  if (!snapshot_) return nullptr;
  switch (when_state_) {
    case When::AfterLastStep:
      return &snapshot_->overlap;
    case When::BeforeLastStep:
      return &snapshot_->overlap_before;
    case When::BeforeOptimisation:
      return &snapshot_->overlap_unoptimised;
  }
  return nullptr;
}

void OverlapPanel::setSnapshot(std::shared_ptr<const RunSnapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  refill();
}

void OverlapPanel::showWhen(When when) {
  when_state_ = when;
  const QSignalBlocker block(when_);
  when_->setCurrentIndex(int(when));
  refill();
}

void OverlapPanel::refill() {
  const int keep = pairs_->currentRow();
  pairs_->setRowCount(0);
  flagged_->setRowCount(0);
  const auto* list = shown();
  if (!list) return;
  const auto& names = snapshot_->session_names;
  pairs_->setRowCount(int(list->size()));
  for (int r = 0; r < int(list->size()); ++r) {
    const auto& p = (*list)[size_t(r)];
    const QStringList cells = {
        names[size_t(p.session_a)] + QStringLiteral(" – ") + names[size_t(p.session_b)],
        QString::number(p.overlap_area_m2, 'f', 0),
        QString::number(p.plane_pairs),
        QString::number(p.separation_mean_m, 'f', 3),
        QString::number(p.separation_p95_m, 'f', 3),
        QString::number(p.dz_mean_m, 'f', 3),
        QString::number(p.dz_abs_p95_m, 'f', 3),
        QString::number(p.flagged.size())};
    for (int c = 0; c < cells.size(); ++c) pairs_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  pairs_->resizeColumnsToContents();
  if (!list->empty()) selectPair(std::clamp(keep, 0, int(list->size()) - 1));
}

void OverlapPanel::selectPair(int row) {
  const auto* list = shown();
  if (!list || row < 0 || row >= int(list->size())) return;
  if (pairs_->currentRow() != row) {
    const QSignalBlocker block(pairs_);
    pairs_->selectRow(row);
  }
  const auto& pair = (*list)[size_t(row)];
  const auto rgb = eval::colourizeDifference(pair.raster, kRangeM);
  if (!rgb.empty()) {
    const QImage image(rgb.data(), pair.raster.width, pair.raster.height, pair.raster.width * 3,
                       QImage::Format_RGB888);
    raster_->setPixmap(QPixmap::fromImage(image.copy())
                           .scaled(raster_->size(), Qt::KeepAspectRatio, Qt::FastTransformation));
  }
  flagged_->setRowCount(int(pair.flagged.size()));
  for (int r = 0; r < int(pair.flagged.size()); ++r) {
    const auto& f = pair.flagged[size_t(r)];
    const QStringList cells = {
        QString::number(f.area_m2, 'f', 0),
        QStringLiteral("%1, %2").arg(f.centre.x(), 0, 'f', 1).arg(f.centre.y(), 0, 'f', 1),
        QString::number(f.mean_dz_m, 'f', 3), QString::number(f.max_abs_dz_m, 'f', 3)};
    for (int c = 0; c < cells.size(); ++c) flagged_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  flagged_->resizeColumnsToContents();
}

bool OverlapPanel::exportCsv(const QString& path, QString* error) const {
  const auto* list = shown();
  if (!list) {
    if (error) *error = tr("No overlap QA to export yet");
    return false;
  }
  std::vector<std::string> names;
  for (const auto& n : snapshot_->session_names) names.push_back(n.toStdString());
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    if (error) *error = tr("%1: %2").arg(path, file.errorString());
    return false;
  }
  const std::string csv = eval::overlapCsv(*list, names);
  if (file.write(csv.data(), qint64(csv.size())) != qint64(csv.size())) {
    if (error) *error = tr("%1: %2").arg(path, file.errorString());
    return false;
  }
  return true;
}

}  // namespace ui
}  // namespace umf
