#pragma once
// The scene-graph panel: sessions as nodes (coloured as in the viewport), inter-session loop
// counts as edges (solid: joined by accepted loops, dashed: only rejected ones), scenes framed,
// the root marked. Clicking an edge lists its loops; choosing one shows its scores and asks
// the main window to show the two submaps before or after ICP.
#include <QWidget>
#include <memory>

#include "ui/pipeline_controller.h"
#include "widgets/retranslator.h"

class QLabel;
class QPushButton;
class QTableWidget;

namespace umf {
namespace widgets {
class GraphView;
}
namespace ui {

class SceneGraphPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SceneGraphPanel(QWidget* parent = nullptr);
  void setSnapshot(std::shared_ptr<const RunSnapshot> snapshot);
  widgets::GraphView* graphView() const { return graph_; }
  QTableWidget* edgeLoops() const { return loops_; }
  /// Lists the loops between two session indices (as a click on their edge does).
  void showEdge(int session_a, int session_b);

 Q_SIGNALS:
  /// Show loop `index`'s submaps, placed by ICP (true) or by the descriptor's guess.
  void showLoopSubmaps(int index, bool after_icp);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void onLoopChosen();
  std::shared_ptr<const RunSnapshot> snapshot_;
  widgets::GraphView* graph_ = nullptr;
  QTableWidget* loops_ = nullptr;
  QLabel* scores_ = nullptr;
  QPushButton* before_ = nullptr;
  QPushButton* after_ = nullptr;
  std::vector<int> listed_;  ///< loop indices of the table rows
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
