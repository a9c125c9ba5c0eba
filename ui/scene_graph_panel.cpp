#include "ui/scene_graph_panel.h"

#include <QEvent>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <map>

#include "ui/loop_text.h"
#include "widgets/graph_view.h"
#include "widgets/point_cloud_viewport.h"

namespace umf {
namespace ui {

SceneGraphPanel::SceneGraphPanel(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("sceneGraphPanel"));
  graph_ = new widgets::GraphView;
  graph_->setObjectName(QStringLiteral("sceneGraphView"));
  texts_.set(graph_, "toolTip",
             QT_TR_NOOP("Sessions and their inter-session loops; click an edge to list them"));
  loops_ = new QTableWidget;
  loops_->setObjectName(QStringLiteral("edgeLoops"));
  loops_->setColumnCount(int(loopColumns().size()));
  texts_.add(loops_, [this] { loops_->setHorizontalHeaderLabels(loopColumns()); });
  loops_->setSelectionBehavior(QAbstractItemView::SelectRows);
  loops_->setSelectionMode(QAbstractItemView::SingleSelection);
  loops_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  loops_->verticalHeader()->setVisible(false);
  loops_->horizontalHeader()->setStretchLastSection(true);
  scores_ = new QLabel;
  scores_->setWordWrap(true);
  scores_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  before_ = new QPushButton;
  after_ = new QPushButton;
  texts_.set(before_, "text", QT_TR_NOOP("Submaps before ICP"));
  texts_.set(after_, "text", QT_TR_NOOP("Submaps after ICP"));
  texts_.set(before_, "toolTip",
             QT_TR_NOOP("Show the two submaps placed by the descriptor's transform"));
  texts_.set(after_, "toolTip", QT_TR_NOOP("Show the two submaps placed by ICP"));
  before_->setEnabled(false), after_->setEnabled(false);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(before_);
  buttons->addWidget(after_);
  buttons->addStretch();
  auto* lower = new QWidget;
  auto* lower_layout = new QVBoxLayout(lower);
  lower_layout->setContentsMargins(0, 0, 0, 0);
  lower_layout->addWidget(loops_, 1);
  lower_layout->addWidget(scores_);
  lower_layout->addLayout(buttons);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(graph_);
  split->addWidget(lower);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(split);
  connect(graph_, &widgets::GraphView::edgeClicked, this, &SceneGraphPanel::showEdge);
  connect(loops_, &QTableWidget::itemSelectionChanged, this, &SceneGraphPanel::onLoopChosen);
  auto emit_show = [this](bool after) {
    const int row = loops_->currentRow();
    if (row >= 0 && row < int(listed_.size())) Q_EMIT showLoopSubmaps(listed_[size_t(row)], after);
  };
  connect(before_, &QPushButton::clicked, this, [emit_show] { emit_show(false); });
  connect(after_, &QPushButton::clicked, this, [emit_show] { emit_show(true); });
  setSnapshot(nullptr);
}

void SceneGraphPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    texts_.retranslate();
    setSnapshot(snapshot_);  // edge labels, the listing and its scores
  }
  QWidget::changeEvent(event);
}

void SceneGraphPanel::setSnapshot(std::shared_ptr<const RunSnapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  std::vector<widgets::GraphNode> nodes;
  std::vector<widgets::GraphEdge> edges;
  if (snapshot_) {
    const auto& s = *snapshot_;
    const auto& g = s.graph;
    for (size_t i = 0; i < s.session_names.size(); ++i) {
      widgets::GraphNode n;
      n.id = int(i);
      n.label = s.session_names[i];
      n.color = widgets::sessionColor(uint16_t(s.session_ids[i]));
      n.component = i < g.scene_of_session.size() ? g.scene_of_session[i] : int(i);
      n.root = false;
      for (const auto& scene : g.scenes)
        if (scene.root == int(i)) n.root = true;
      nodes.push_back(n);
    }
    for (const auto& e : g.edges) {
      if (e.loops_accepted + e.loops_rejected == 0) continue;
      widgets::GraphEdge edge;
      edge.a = e.a, edge.b = e.b;
      edge.accepted = e.connected;
      edge.weight = e.loops_accepted;
      edge.label = tr("%1 ✓ / %2 ✗").arg(e.loops_accepted).arg(e.loops_rejected);
      edges.push_back(edge);
    }
  }
  graph_->setGraph(std::move(nodes), std::move(edges));
  loops_->setRowCount(0);
  listed_.clear();
  before_->setEnabled(false), after_->setEnabled(false);
  scores_->setText(tr("Click an edge of the graph, then a loop."));
}

void SceneGraphPanel::showEdge(int a, int b) {
  loops_->setRowCount(0);
  listed_.clear();
  if (!snapshot_) return;
  const auto& s = *snapshot_;
  for (size_t i = 0; i < s.loops.size(); ++i) {
    const auto& l = s.loops[i];
    if ((l.session_a == a && l.session_b == b) || (l.session_a == b && l.session_b == a))
      listed_.push_back(int(i));
  }
  loops_->setRowCount(int(listed_.size()));
  for (int r = 0; r < int(listed_.size()); ++r) {
    const QStringList cells = loopRow(s, size_t(listed_[size_t(r)]));
    for (int c = 0; c < cells.size(); ++c) loops_->setItem(r, c, new QTableWidgetItem(cells[c]));
  }
  loops_->resizeColumnsToContents();
  scores_->setText(tr("%1 loops between %2 and %3")
                       .arg(listed_.size())
                       .arg(s.session_names[size_t(a)], s.session_names[size_t(b)]));
}

void SceneGraphPanel::onLoopChosen() {
  const int row = loops_->currentRow();
  const bool valid = snapshot_ && row >= 0 && row < int(listed_.size());
  before_->setEnabled(valid), after_->setEnabled(valid);
  if (valid) scores_->setText(loopScores(*snapshot_, size_t(listed_[size_t(row)])));
}

}  // namespace ui
}  // namespace umf
