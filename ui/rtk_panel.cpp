#include "ui/rtk_panel.h"

#include <QComboBox>
#include <QEvent>
#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <cmath>

#include "widgets/series_plot.h"

namespace umf {
namespace ui {

RtkPanel::RtkPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("rtkPanel"));
  auto* layout = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  session_ = new QComboBox;
  session_->setObjectName(QStringLiteral("rtkSession"));
  axis_ = new QComboBox;
  axis_->addItems({QString(), QString(), QString()});
  texts_.add(axis_, [this] {
    const QStringList names = {tr("East"), tr("North"), tr("Up")};
    for (int i = 0; i < names.size(); ++i) axis_->setItemText(i, names[i]);
  });
  auto* session_label = new QLabel;
  texts_.set(session_label, "text", QT_TR_NOOP("Session:"));
  auto* axis_label = new QLabel;
  texts_.set(axis_label, "text", QT_TR_NOOP("Axis:"));
  row->addWidget(session_label);
  row->addWidget(session_, 1);
  row->addWidget(axis_label);
  row->addWidget(axis_);
  layout->addLayout(row);
  summary_ = new QLabel;
  summary_->setObjectName(QStringLiteral("rtkSummary"));
  summary_->setWordWrap(true);
  layout->addWidget(summary_);
  alignment_ = new widgets::SeriesPlot;
  alignment_->setObjectName(QStringLiteral("dtwPlot"));
  gp_ = new widgets::SeriesPlot;
  gp_->setObjectName(QStringLiteral("gpPlot"));
  layout->addWidget(alignment_, 1);
  layout->addWidget(gp_, 1);
  connect(session_, &QComboBox::currentIndexChanged, this, &RtkPanel::showSession);
  connect(axis_, &QComboBox::currentIndexChanged, this,
          [this] { showSession(session_->currentIndex()); });
}

void RtkPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    texts_.retranslate();
    showSession(session_->currentIndex());  // summary and plot titles
  }
  QWidget::changeEvent(event);
}

void RtkPanel::setWorkspace(std::shared_ptr<const pipeline::Workspace> workspace) {
  workspace_ = std::move(workspace);
  const QSignalBlocker block(session_);
  session_->clear();
  for (const auto& s : workspace_->summaries) session_->addItem(QString::fromStdString(s.name));
  showSession(0);
}

void RtkPanel::showSession(int index) {
  alignment_->clear();
  gp_->clear();
  if (!workspace_ || index < 0 || index >= int(workspace_->own_rtk.sessions.size())) return;
  const auto& r = workspace_->own_rtk.sessions[size_t(index)];
  const auto& session = workspace_->sessions[size_t(index)];
  if (!r.ok) {
    summary_->setText(tr("No RTK alignment: %1").arg(QString::fromStdString(r.message)));
    return;
  }
  summary_->setText(
      tr("Δt (DTW) = %1 s, refined Δt = %2 s (t_rtk + Δt = t_odometry); GP ℓ = %3 s, σ_f = %4 m, "
         "λ = %5; RTK-to-scene RMSE %6 m over %7 pairs%8")
          .arg(r.offset_dtw_s, 0, 'f', 4)
          .arg(r.offset_refined_s, 0, 'f', 4)
          .arg(r.gp.hyper.length_s, 0, 'f', 2)
          .arg(r.gp.hyper.sigma_f_m, 0, 'f', 3)
          .arg(r.gp.hyper.lambda, 0, 'f', 2)
          .arg(r.residual_rmse_m, 0, 'f', 3)
          .arg(r.pairs_used)
          .arg(r.yaw_only ? tr(" (yaw-only fit: straight start-up)") : QString()));
  // Displacement sequences on the odometry clock: RTK raw, then shifted by Δt.
  const double t0 = r.odometry_window.t_s.front();
  QVector<QPointF> odom, raw, shifted;
  for (size_t i = 0; i < r.odometry_window.t_s.size(); ++i)
    odom.append({r.odometry_window.t_s[i] - t0, r.odometry_window.displacement_m[i]});
  for (size_t j = 0; j < r.rtk_window.t_s.size(); ++j) {
    raw.append({r.rtk_window.t_s[j] - t0, r.rtk_window.displacement_m[j]});
    shifted.append({r.rtk_window.t_s[j] + r.offset_s - t0, r.rtk_window.displacement_m[j]});
  }
  alignment_->setTitles(tr("Start-up displacement: DTW clock alignment"), tr("odometry time (s)"),
                        tr("displacement (m)"));
  alignment_->addScatter(tr("RTK, raw time"), raw, QColor(160, 160, 160), 4.0);
  alignment_->addScatter(tr("RTK, aligned"), shifted, QColor(220, 60, 40), 6.0);
  alignment_->addLine(tr("odometry"), odom, QColor(30, 110, 200), 2.5);
  // GP band per axis on the RTK clock, relative to the first scan.
  const int axis = std::max(0, axis_->currentIndex());
  const io::EnuFrame frame(workspace_->origin.value_or(io::Geodetic{}));
  const double g0 = session.poses.front().t_s - r.offset_s;
  QVector<QPointF> mean, lower, upper, fixed, other;
  QVector<std::pair<qreal, qreal>> gaps;
  for (const auto& p : r.predictions) {
    const double t = p.t_s - g0, sd = std::sqrt(p.variance[axis]);
    mean.append({t, p.mean[axis]});
    lower.append({t, p.mean[axis] - 2 * sd});
    upper.append({t, p.mean[axis] + 2 * sd});
    if (p.in_gap) {
      if (!gaps.isEmpty() && t - gaps.back().second < 0.25)
        gaps.back().second = t;
      else
        gaps.append({t, t});
    }
  }
  for (const auto& s : session.rtk) {
    const QPointF point(s.t_s - g0, frame.toEnu(s.position)[axis]);
    (s.fix == io::FixType::RtkFixed ? fixed : other).append(point);
  }
  gp_->setTitles(tr("MOGP-RTK: mean and ±2σ at every scan time"),
                 tr("RTK time since the first scan (s)"), tr("%1 (m)").arg(axis_->currentText()));
  gp_->addBand(tr("±2σ"), lower, upper, QColor(250, 170, 40));
  gp_->addLine(tr("GP mean"), mean, QColor(200, 90, 0), 1.5);
  gp_->addScatter(tr("RTK fixed"), fixed, QColor(40, 150, 60), 4.0);
  gp_->addScatter(tr("RTK float / single"), other, QColor(190, 40, 160), 4.0);
  gp_->addSpans(tr("dropout"), gaps, QColor(120, 120, 120));
}

}  // namespace ui
}  // namespace umf
