#pragma once
// Shared wording for loops: table columns, the decision a verdict makes, the scores text.
#include <QString>
#include <QStringList>

#include "project/project.h"
#include "ui/pipeline_controller.h"

namespace umf {
namespace ui {

QStringList loopColumns();
/// One table row for loop `index` of the snapshot.
QStringList loopRow(const RunSnapshot& snapshot, size_t index);
/// Every stage's scores, multi-line, for the loop detail view.
QString loopScores(const RunSnapshot& snapshot, size_t index);
/// The project decision that identifies this loop, with the given verdict.
project::LoopDecision loopDecision(const RunSnapshot& snapshot, size_t index,
                                   project::LoopVerdict verdict);
/// "flight-01 +61.7 s ↔ flight-02 +12.3 s": times relative to each session's first scan.
QString loopName(const RunSnapshot& snapshot, size_t index);
/// The loop's absolute times on each session's odometry clock (the name's tooltip).
QString loopAbsoluteTimes(const RunSnapshot& snapshot, size_t index);
/// "flight-01 +61.7 s": a time on session `session`'s odometry clock, relative to its start.
QString sessionTime(const RunSnapshot& snapshot, int session, double t_s);

}  // namespace ui
}  // namespace umf
