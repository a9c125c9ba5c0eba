#include "widgets/graph_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <map>

namespace umf {
namespace widgets {
namespace {
double distanceToSegment(const QPointF& p, const QPointF& a, const QPointF& b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  const QPointF d = p - (a + t * ab);
  return std::hypot(d.x(), d.y());
}
}  // namespace

GraphView::GraphView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(240, 180);
  setMouseTracking(false);
}

void GraphView::setGraph(std::vector<GraphNode> nodes, std::vector<GraphEdge> edges) {
  nodes_ = std::move(nodes);
  edges_ = std::move(edges);
  selected_edge_ = -1;
  layout();
  update();
}

int GraphView::componentCount() const {
  std::vector<int> components;
  for (const auto& n : nodes_) components.push_back(n.component);
  std::sort(components.begin(), components.end());
  return int(std::unique(components.begin(), components.end()) - components.begin());
}

// Components side by side, each on a circle; the root first (at the top).
void GraphView::layout() {
  positions_.assign(nodes_.size(), QPointF(-1, -1));
  std::map<int, std::vector<size_t>> by_component;
  for (size_t i = 0; i < nodes_.size(); ++i) by_component[nodes_[i].component].push_back(i);
  if (by_component.empty()) return;
  const double cell_w = double(width()) / double(by_component.size());
  const double h = height();
  node_radius_ = std::clamp(std::min(cell_w, h) / 10.0, 10.0, 22.0);
  int column = 0;
  for (auto& [component, members] : by_component) {
    std::stable_sort(members.begin(), members.end(),
                     [&](size_t x, size_t y) { return nodes_[x].root > nodes_[y].root; });
    const QPointF centre(cell_w * (column + 0.5), h * 0.5 + 8);
    const double r = members.size() == 1 ? 0.0 : std::min(cell_w, h) * 0.5 - node_radius_ - 22;
    for (size_t k = 0; k < members.size(); ++k) {
      const double angle = -M_PI / 2 + 2 * M_PI * double(k) / double(members.size());
      positions_[members[k]] = centre + QPointF(r * std::cos(angle), r * std::sin(angle));
    }
    ++column;
  }
}

QPointF GraphView::nodePosition(int id) const {
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].id == id) return positions_[i];
  return {-1, -1};
}

int GraphView::edgeAt(const QPointF& pos) const {
  int best = -1;
  double best_d = 6.0;
  for (size_t e = 0; e < edges_.size(); ++e) {
    const QPointF a = nodePosition(edges_[e].a), b = nodePosition(edges_[e].b);
    if (const double d = distanceToSegment(pos, a, b); d < best_d) best = int(e), best_d = d;
  }
  return best;
}

int GraphView::nodeAt(const QPointF& pos) const {
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const QPointF d = pos - positions_[i];
    if (std::hypot(d.x(), d.y()) <= node_radius_) return nodes_[i].id;
  }
  return -1;
}

void GraphView::setSelectedEdge(int index) {
  selected_edge_ = index;
  update();
}

void GraphView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  layout();
}

void GraphView::mousePressEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  if (const int node = nodeAt(pos); node >= 0) {
    Q_EMIT nodeClicked(node);
    return;
  }
  if (const int e = edgeAt(pos); e >= 0) {
    setSelectedEdge(e);
    Q_EMIT edgeClicked(edges_[size_t(e)].a, edges_[size_t(e)].b);
  }
}

void GraphView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), palette().base());
  const QColor text = palette().text().color();
  // Component frames.
  std::map<int, QRectF> frames;
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const QRectF box(positions_[i] - QPointF(node_radius_, node_radius_),
                     QSizeF(2 * node_radius_, 2 * node_radius_));
    auto [it, fresh] = frames.try_emplace(nodes_[i].component, box);
    if (!fresh) it->second = it->second.united(box);
  }
  p.setPen(QPen(palette().mid().color(), 1, Qt::DotLine));
  for (const auto& [component, box] : frames) {
    p.drawRoundedRect(box.adjusted(-14, -20, 14, 14), 8, 8);
    p.drawText(box.adjusted(-10, -18, 10, 0).topLeft() + QPointF(0, 10),
               tr("scene %1").arg(component));
  }
  for (size_t e = 0; e < edges_.size(); ++e) {
    const auto& edge = edges_[e];
    const QPointF a = nodePosition(edge.a), b = nodePosition(edge.b);
    QPen pen(edge.accepted ? QColor(60, 170, 90) : QColor(200, 70, 60),
             1.5 + std::min(5.0, 0.5 * edge.weight), edge.accepted ? Qt::SolidLine : Qt::DashLine);
    if (int(e) == selected_edge_) pen.setColor(QColor(240, 190, 40));
    p.setPen(pen);
    p.drawLine(a, b);
    const QPointF mid = a + 0.38 * (b - a);  // off-centre: crossing edges keep their labels apart
    p.setPen(text);
    p.drawText(QRectF(mid - QPointF(40, 18), QSizeF(80, 16)), Qt::AlignCenter, edge.label);
  }
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const auto& n = nodes_[i];
    p.setPen(QPen(n.root ? QColor(250, 250, 250) : n.color.darker(150), n.root ? 3.5 : 1.5));
    p.setBrush(n.color);
    p.drawEllipse(positions_[i], node_radius_, node_radius_);
    p.setPen(text);
    p.drawText(QRectF(positions_[i] + QPointF(-60, node_radius_ + 1), QSizeF(120, 16)),
               Qt::AlignCenter, n.root ? tr("%1 (root)").arg(n.label) : n.label);
  }
}

}  // namespace widgets
}  // namespace umf
