#include "ui/sessions_panel.h"

#include <QHeaderView>

namespace umf {
namespace ui {

SessionsPanel::SessionsPanel(QWidget* parent) : QTableWidget(parent) {
  setObjectName(QStringLiteral("sessionsTable"));
  setColumnCount(9);
  setHorizontalHeaderLabels({tr("Session"), tr("Id"), tr("Scans"), tr("Duration (s)"),
                             tr("Length (m)"), tr("RTK fixed / float / single"),
                             tr("Clock offset (s)"), tr("RTK residual (m)"), tr("Warnings")});
  horizontalHeader()->setStretchLastSection(true);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  verticalHeader()->setVisible(false);
}

void SessionsPanel::setSessions(const std::vector<pipeline::SessionSummary>& sessions) {
  setRowCount(int(sessions.size()));
  for (int r = 0; r < int(sessions.size()); ++r) {
    const auto& s = sessions[size_t(r)];
    const QStringList cells = {
        QString::fromStdString(s.name),
        QString::number(s.id),
        QString::number(s.scans),
        QString::number(s.duration_s, 'f', 1),
        QString::number(s.length_m, 'f', 0),
        s.rtk_samples ? QStringLiteral("%1 % / %2 % / %3 %")
                            .arg(100 * s.fixed_share, 0, 'f', 0)
                            .arg(100 * s.float_share, 0, 'f', 0)
                            .arg(100 * s.single_share, 0, 'f', 0)
                      : tr("no RTK"),
        s.rtk_aligned ? QString::number(s.time_offset_s, 'f', 4) : tr("—"),
        s.rtk_aligned ? QString::number(s.rtk_rmse_m, 'f', 3) : tr("—"),
        QString::fromStdString([&] {
          std::string all;
          for (const auto& w : s.warnings) all += (all.empty() ? "" : "; ") + w;
          return all;
        }()),
    };
    for (int c = 0; c < cells.size(); ++c) setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  resizeColumnsToContents();
}

}  // namespace ui
}  // namespace umf
