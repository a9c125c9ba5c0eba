#include "ui/sessions_panel.h"

#include <QEvent>
#include <QHeaderView>
#include <cmath>

#include "ui/pipeline_controller.h"
#include "widgets/point_cloud_viewport.h"

namespace umf {
namespace ui {

SessionsPanel::SessionsPanel(QWidget* parent) : QTableWidget(parent) {
  setObjectName(QStringLiteral("sessionsTable"));
  setColumnCount(ColumnCount);
  texts_.add(this, [this] { retranslateHeader(); });
  horizontalHeader()->setStretchLastSection(true);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  verticalHeader()->setVisible(false);
  connect(this, &QTableWidget::cellDoubleClicked, this, [this](int row, int column) {
    if (column == Name && row < int(ids_.size())) Q_EMIT colorRequested(ids_[size_t(row)]);
  });
  connect(this, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (filling_ || item->row() >= int(ids_.size())) return;
    const bool on = item->checkState() == Qt::Checked;
    if (item->column() == Visible) Q_EMIT visibilityToggled(ids_[size_t(item->row())], on);
    if (item->column() == Fixed) Q_EMIT fixedToggled(ids_[size_t(item->row())], on);
    if (item->column() == RtkStatus && (item->flags() & Qt::ItemIsUserCheckable))
      Q_EMIT forceRtkToggled(ids_[size_t(item->row())], on);
  });
}

void SessionsPanel::retranslateHeader() {
  setHorizontalHeaderLabels({tr("Show"), tr("Fixed"), tr("Session"), tr("Id"), tr("Scans"),
                             tr("Duration (s)"), tr("Length (m)"), tr("RTK fixed / float / single"),
                             tr("Clock offset (s)"), tr("RTK residual (m)"), tr("RTK status"),
                             tr("Scene"), tr("Drift (m)"), tr("Warnings")});
  horizontalHeaderItem(Visible)->setToolTip(tr("Show the session in the viewport"));
  horizontalHeaderItem(Fixed)->setToolTip(
      tr("Hold the session constant in the optimisation (e.g. a surveyed reference flight)"));
  horizontalHeaderItem(RtkStatus)->setToolTip(
      tr("ok, suspect, rtk_rejected (left out of the georeference and the optimisation), "
         "rtk_bias_corrected (a constant offset taken off) or rtk_forced; check a rejected "
         "session to keep its RTK anyway"));
  horizontalHeaderItem(Drift)->setToolTip(
      tr("How far the optimisation moved the session's last pose from its RTK-georeferenced "
         "odometry"));
  horizontalHeaderItem(Name)->setToolTip(tr("Double-click a name to choose the session's colour"));
  for (int r = 0; r < rowCount(); ++r)
    if (auto* cell = item(r, Rtk); cell && cell->data(Qt::UserRole).toBool())
      cell->setText(tr("no RTK"));
}

void SessionsPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) texts_.retranslate();
  QTableWidget::changeEvent(event);
}

int SessionsPanel::sessionId(int row) const {
  return row >= 0 && row < int(ids_.size()) ? ids_[size_t(row)] : -1;
}

void SessionsPanel::setSessions(const std::vector<pipeline::SessionSummary>& sessions) {
  filling_ = true;
  setRowCount(int(sessions.size()));
  ids_.clear();
  for (int r = 0; r < int(sessions.size()); ++r) {
    const auto& s = sessions[size_t(r)];
    ids_.push_back(s.id);
    for (int c : {int(Visible), int(Fixed)}) {
      auto* check = new QTableWidgetItem;
      check->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled | Qt::ItemIsSelectable);
      check->setCheckState(c == Visible ? Qt::Checked : Qt::Unchecked);
      setItem(r, c, check);
    }
    std::string warnings;
    for (const auto& w : s.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
    const std::vector<std::pair<int, QString>> cells = {
        {Name, QString::fromStdString(s.name)},
        {Id, QString::number(s.id)},
        {Scans, QString::number(s.scans)},
        {Duration, QString::number(s.duration_s, 'f', 1)},
        {Length, QString::number(s.length_m, 'f', 0)},
        {Rtk, s.rtk_samples ? QStringLiteral("%1 % / %2 % / %3 %")
                                  .arg(100 * s.fixed_share, 0, 'f', 0)
                                  .arg(100 * s.float_share, 0, 'f', 0)
                                  .arg(100 * s.single_share, 0, 'f', 0)
                            : tr("no RTK")},
        {Offset, s.rtk_aligned ? QString::number(s.time_offset_s, 'f', 4) : tr("—")},
        {Residual, s.rtk_aligned ? QString::number(s.rtk_rmse_m, 'f', 3) : tr("—")},
        {RtkStatus, tr("—")},
        {Scene, tr("—")},
        {Drift, tr("—")},
        {Warnings, QString::fromStdString(warnings)},
    };
    for (const auto& [c, text] : cells) setItem(r, c, new QTableWidgetItem(text));
    item(r, Name)->setForeground(widgets::sessionColor(uint16_t(s.id)));
    item(r, Rtk)->setData(Qt::UserRole, s.rtk_samples == 0);  // "no RTK": retranslated
  }
  resizeColumnsToContents();
  filling_ = false;
}

void SessionsPanel::setProjectFlags(const project::Project& project) {
  filling_ = true;
  for (int r = 0; r < rowCount(); ++r)
    if (const auto* entry = project.session(ids_[size_t(r)])) {
      item(r, Visible)->setCheckState(entry->visible ? Qt::Checked : Qt::Unchecked);
      item(r, Fixed)->setCheckState(entry->fixed ? Qt::Checked : Qt::Unchecked);
      if (item(r, RtkStatus)->flags() & Qt::ItemIsUserCheckable)
        item(r, RtkStatus)->setCheckState(entry->force_rtk ? Qt::Checked : Qt::Unchecked);
      item(r, Name)->setForeground(entry->color ? QColor(QRgb(entry->color))
                                                : widgets::sessionColor(uint16_t(entry->id)));
    }
  filling_ = false;
}

void SessionsPanel::setRun(const RunSnapshot& snapshot, const std::vector<Trajectory>& odometry) {
  filling_ = true;
  for (int r = 0; r < rowCount() && r < int(snapshot.session_ids.size()); ++r) {
    const size_t s = size_t(r);
    const auto& g = snapshot.graph;
    const QString scene =
        s < g.scene_of_session.size() ? QString::number(g.scene_of_session[s]) : tr("—");
    item(r, Scene)->setText(scene);
    QString drift = tr("—");
    if (snapshot.reached >= pipeline::Stage::Coarse && s < odometry.size() &&
        !odometry[s].empty() && s < snapshot.poses.size())
      drift = QString::number((snapshot.poses[s].back().T_world_body.translation() -
                               odometry[s].back().T_world_body.translation())
                                  .norm(),
                              'f', 2);
    item(r, Drift)->setText(drift);
    auto* status = item(r, RtkStatus);
    status->setText(s < snapshot.rtk_status.size() ? QString::fromStdString(snapshot.rtk_status[s])
                                                   : tr("—"));
    const bool rejected =
        s < snapshot.rtk_rejected_by_check.size() && snapshot.rtk_rejected_by_check[s];
    status->setFlags(rejected ? Qt::ItemIsUserCheckable | Qt::ItemIsEnabled | Qt::ItemIsSelectable
                              : Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    if (rejected)
      status->setCheckState(snapshot.rtk_status[s] == "rtk_forced" ? Qt::Checked : Qt::Unchecked);
    else
      status->setData(Qt::CheckStateRole, QVariant());
    showFlags(r, s < snapshot.session_flags.size() ? snapshot.session_flags[s]
                                                   : std::vector<std::string>{});
    showOffset(r, snapshot);
  }
  resizeColumnsToContents();
  filling_ = false;
}

// After the RTK stage the offset the map uses; the coarse graph's correction in the tooltip.
void SessionsPanel::showOffset(int row, const RunSnapshot& snapshot) {
  const size_t s = size_t(row);
  if (snapshot.reached < pipeline::Stage::Rtk || s >= snapshot.time_offsets_s.size() ||
      s >= snapshot.rtk_status.size() || snapshot.rtk_status[s] == "none")
    return;
  auto* cell = item(row, Offset);
  cell->setText(QString::number(snapshot.time_offsets_s[s], 'f', 4));
  const double correction =
      s < snapshot.clock_corrections_s.size() ? snapshot.clock_corrections_s[s] : std::nan("");
  const QString note = std::isnan(correction)
                           ? tr("clock offset of the RTK stage")
                           : tr("RTK stage %1 s, corrected by the coarse graph by %2 ms")
                                 .arg(snapshot.time_offsets_s[s] - correction, 0, 'f', 4)
                                 .arg(1e3 * correction, 0, 'f', 1);
  // The row's flag reasons (showFlags) stay below the note.
  const QString flags = cell->toolTip();
  cell->setToolTip(flags.isEmpty() ? note : note + '\n' + flags);
}

// A flagged session's row turns red, its reasons in the tooltip and the warnings column.
void SessionsPanel::showFlags(int row, const std::vector<std::string>& messages) {
  QString text;
  for (const auto& m : messages) text += (text.isEmpty() ? "" : "\n") + QString::fromStdString(m);
  const QBrush background = messages.empty() ? QBrush() : QBrush(QColor(255, 205, 205));
  for (int c = 0; c < columnCount(); ++c)
    if (auto* cell = item(row, c)) {
      cell->setBackground(background);
      cell->setToolTip(text);
    }
  if (!messages.empty())
    item(row, Warnings)->setText(QString(text).replace('\n', QStringLiteral("; ")));
}

}  // namespace ui
}  // namespace umf
