#pragma once
// A small graph drawing: nodes grouped into components (each laid out on its own circle,
// components side by side), edges with a label and two styles (solid: accepted, dashed:
// rejected), one root node per component marked. Plain data in; emits which node or edge was
// clicked. Knows nothing of sessions or loops.
#include <QColor>
#include <QString>
#include <QWidget>
#include <vector>

namespace umf {
namespace widgets {

struct GraphNode {
  int id = 0;  ///< the caller's id, reported back on clicks
  QString label;
  QColor color;
  int component = 0;
  bool root = false;
};

struct GraphEdge {
  int a = 0, b = 0;  ///< node ids
  QString label;
  bool accepted = true;  ///< false: drawn dashed
  int weight = 1;        ///< line width grows with it
};

class GraphView : public QWidget {
  Q_OBJECT
 public:
  explicit GraphView(QWidget* parent = nullptr);

  void setGraph(std::vector<GraphNode> nodes, std::vector<GraphEdge> edges);
  int nodeCount() const { return int(nodes_.size()); }
  int edgeCount() const { return int(edges_.size()); }
  int componentCount() const;
  /// Centre of a node in widget coordinates (for tests and overlays); (-1, -1) if unknown.
  QPointF nodePosition(int id) const;
  /// The edge index under a widget position (within a few pixels), or -1.
  int edgeAt(const QPointF& pos) const;
  int nodeAt(const QPointF& pos) const;
  void setSelectedEdge(int index);
  int selectedEdge() const { return selected_edge_; }
  QSize sizeHint() const override { return {420, 300}; }

 Q_SIGNALS:
  void edgeClicked(int a, int b);
  void nodeClicked(int id);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void layout();
  std::vector<GraphNode> nodes_;
  std::vector<GraphEdge> edges_;
  std::vector<QPointF> positions_;  ///< per node
  int selected_edge_ = -1;
  double node_radius_ = 18.0;
};

}  // namespace widgets
}  // namespace umf
