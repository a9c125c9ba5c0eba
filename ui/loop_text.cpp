#include "ui/loop_text.h"

#include <QCoreApplication>
#include <cmath>

#include "optim/pose_graph.h"

namespace umf {
namespace ui {
namespace {
/// The translation context of the loop wording (free functions have no tr() of their own).
struct LoopText {
  Q_DECLARE_TR_FUNCTIONS(LoopText)
};
}  // namespace

QStringList loopColumns() {
  return {LoopText::tr("Loop"),
          LoopText::tr("Kind"),
          LoopText::tr("Status"),
          LoopText::tr("Votes"),
          LoopText::tr("ICP fitness"),
          LoopText::tr("ICP RMSE (m)"),
          LoopText::tr("RANSAC residual (m)"),
          LoopText::tr("Reason")};
}

QString sessionTime(const RunSnapshot& s, int session, double t_s) {
  const size_t k = size_t(session);
  const QString name = k < s.session_names.size() ? s.session_names[k] : QStringLiteral("?");
  const double start = k < s.session_start_s.size() ? s.session_start_s[k] : 0.0;
  return QStringLiteral("%1 +%2 s").arg(name).arg(t_s - start, 0, 'f', 1);
}

QString loopName(const RunSnapshot& s, size_t i) {
  const auto& l = s.loops[i];
  return QStringLiteral("%1 ↔ %2").arg(sessionTime(s, l.session_a, l.time_a),
                                       sessionTime(s, l.session_b, l.time_b));
}

QString loopAbsoluteTimes(const RunSnapshot& s, size_t i) {
  const auto& l = s.loops[i];
  auto absolute = [&](int session, double t) {
    return LoopText::tr("%1 at t = %2 s (odometry clock)")
        .arg(s.session_names[size_t(session)])
        .arg(t, 0, 'f', 3);
  };
  return absolute(l.session_a, l.time_a) + QStringLiteral("\n") + absolute(l.session_b, l.time_b);
}

QStringList loopRow(const RunSnapshot& s, size_t i) {
  const auto& l = s.loops[i];
  QString status = l.accepted ? LoopText::tr("accepted") : LoopText::tr("rejected");
  if (l.manual)
    status += LoopText::tr(" (manual)");
  else if (l.forced)
    status += LoopText::tr(" (by user)");
  return {loopName(s, i),
          l.kind == graph::LoopKind::Inter ? LoopText::tr("inter-session")
                                           : LoopText::tr("intra-session"),
          status,
          QString::number(l.votes),
          QString::number(l.icp_fitness, 'f', 2),
          QString::number(l.icp_rmse_m, 'f', 3),
          l.kind == graph::LoopKind::Inter ? QString::number(l.ransac_residual_m, 'f', 2)
                                           : QStringLiteral("—"),
          QString::fromStdString(l.reason)};
}

QString loopScores(const RunSnapshot& s, size_t i) {
  const auto& l = s.loops[i];
  const Eigen::Vector3d t = l.T_a_b.translation();
  const double angle = Eigen::AngleAxisd(l.T_a_b.rotation()).angle() * 180.0 / M_PI;
  QString text = QStringLiteral("<b>%1</b><br>").arg(loopName(s, i));
  text += LoopText::tr("descriptor: %1 votes, %2 consistent triangle pairs, plane overlap %3<br>")
              .arg(l.votes)
              .arg(l.consistent_pairs)
              .arg(l.plane_overlap, 0, 'f', 2);
  text += LoopText::tr("ICP: fitness %1, RMSE %2 m, moved the guess by %3 m<br>")
              .arg(l.icp_fitness, 0, 'f', 2)
              .arg(l.icp_rmse_m, 0, 'f', 3)
              .arg((l.T_a_b.translation() - l.T_a_b_guess.translation()).norm(), 0, 'f', 2);
  if (const std::optional<Eigen::Vector3d> sigma = optim::translationSigmas(l.information))
    text += LoopText::tr("ICP translation σ %1 m (best direction) to %2 m (worst)<br>")
                .arg(sigma->x(), 0, 'g', 2)
                .arg(sigma->z(), 0, 'g', 2);
  text += LoopText::tr("transform: %1 m, %2°<br>").arg(t.norm(), 0, 'f', 2).arg(angle, 0, 'f', 1);
  if (l.kind == graph::LoopKind::Intra)
    text +=
        LoopText::tr("odometry disagreement %1 m<br>").arg(l.odometry_disagreement_m, 0, 'f', 2);
  else
    text += LoopText::tr("RANSAC residual %1 m<br>").arg(l.ransac_residual_m, 0, 'f', 2);
  text += LoopText::tr("tilt between the odometry frames %1°<br>").arg(l.tilt_deg, 0, 'f', 2);
  if (l.rtk_disagreement_m >= 0.0)
    text += LoopText::tr("disagreement with the RTK-only placement %1 m<br>")
                .arg(l.rtk_disagreement_m, 0, 'f', 1);
  text += l.accepted ? LoopText::tr("<b>accepted</b>")
                     : LoopText::tr("<b>rejected</b>: %1").arg(QString::fromStdString(l.reason));
  return text;
}

project::LoopDecision loopDecision(const RunSnapshot& s, size_t i, project::LoopVerdict verdict) {
  const auto& l = s.loops[i];
  project::LoopDecision d;
  d.session_a = s.session_ids[size_t(l.session_a)];
  d.session_b = s.session_ids[size_t(l.session_b)];
  d.time_a = l.time_a, d.time_b = l.time_b;
  d.verdict = verdict;
  d.T_a_b = l.T_a_b_guess.matrix();
  return d;
}

}  // namespace ui
}  // namespace umf
