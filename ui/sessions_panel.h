#pragma once
// The session table: scans, duration, length, RTK fix-type shares, clock offset, RTK-to-scene
// residual and warnings, one row per session.
#include <QTableWidget>
#include <vector>

#include "pipeline/workspace.h"

namespace umf {
namespace ui {

class SessionsPanel : public QTableWidget {
  Q_OBJECT
 public:
  explicit SessionsPanel(QWidget* parent = nullptr);
  void setSessions(const std::vector<pipeline::SessionSummary>& sessions);
};

}  // namespace ui
}  // namespace umf
