#pragma once
// The session table: visibility and "held fixed" check boxes, scans, duration, length, RTK
// fix-type shares, clock offset, RTK-to-scene residual, RTK status (a rejected session's RTK can
// be kept by the user), scene graph, drift estimate (how far
// the optimiser moved the session's last pose from its odometry) and warnings.
#include <QTableWidget>
#include <vector>

#include "pipeline/workspace.h"
#include "project/project.h"
#include "widgets/retranslator.h"

namespace umf {
namespace ui {

struct RunSnapshot;

class SessionsPanel : public QTableWidget {
  Q_OBJECT
 public:
  enum Column {
    Visible,
    Fixed,
    Name,
    Id,
    Scans,
    Duration,
    Length,
    Rtk,
    Offset,
    Residual,
    RtkStatus,
    Scene,
    Drift,
    Warnings,
    ColumnCount
  };
  explicit SessionsPanel(QWidget* parent = nullptr);
  void setSessions(const std::vector<pipeline::SessionSummary>& sessions);
  /// Visibility and fixed flags from the project (by session id).
  void setProjectFlags(const project::Project& project);
  /// Scene membership and drift estimates from the latest run.
  void setRun(const RunSnapshot& snapshot, const std::vector<Trajectory>& odometry_enu);
  int sessionId(int row) const;

 Q_SIGNALS:
  void visibilityToggled(int session_id, bool visible);
  void fixedToggled(int session_id, bool fixed);
  /// The user keeps (or no longer keeps) the RTK of a session its self-check rejected.
  void forceRtkToggled(int session_id, bool force);
  /// The user double-clicked a session's name: choose its colour.
  void colorRequested(int session_id);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void retranslateHeader();
  void showFlags(int row, const std::vector<std::string>& messages);
  void showOffset(int row, const RunSnapshot& snapshot);
  std::vector<int> ids_;
  bool filling_ = false;
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
