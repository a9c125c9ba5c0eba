#include "ui/loops_panel.h"

#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QEvent>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <set>

#include "ui/loop_text.h"
#include "ui/project_document.h"

namespace umf {
namespace ui {
namespace {
enum StatusFilter { All, Accepted, Rejected, Inter, Intra, Manual, UserDecided };
}

LoopsPanel::LoopsPanel(ProjectDocument* document, PipelineController* controller, QWidget* parent)
    : QWidget(parent), document_(document), controller_(controller) {
  setObjectName(QStringLiteral("loopsPanel"));
  status_ = new QComboBox;
  status_->setObjectName(QStringLiteral("loopFilter"));
  status_->addItems(QStringList(7, QString()));
  texts_.add(status_, [this] {
    const QStringList names = {tr("All loops"),          tr("Accepted"),      tr("Rejected"),
                               tr("Inter-session"),      tr("Intra-session"), tr("Manual"),
                               tr("Decided by the user")};
    for (int i = 0; i < names.size(); ++i) status_->setItemText(i, names[i]);
  });
  search_ = new QLineEdit;
  texts_.set(search_, "placeholderText", QT_TR_NOOP("Filter by session or reason…"));
  search_->setClearButtonEnabled(true);
  table_ = new QTableWidget;
  table_->setObjectName(QStringLiteral("loopTable"));
  table_->setColumnCount(int(loopColumns().size()));
  texts_.add(table_, [this] { table_->setHorizontalHeaderLabels(loopColumns()); });
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->setVisible(false);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setSortingEnabled(false);
  auto button = [this](const char* text, const char* tip) {
    auto* b = new QPushButton;
    texts_.set(b, "text", text);
    texts_.set(b, "toolTip", tip);
    return b;
  };
  reject_ = button(QT_TR_NOOP("Reject"),
                   QT_TR_NOOP("Reject the selected loops: the optimiser will not use them"));
  accept_ = button(QT_TR_NOOP("Accept"),
                   QT_TR_NOOP("Accept the selected loops even where RANSAC disagrees"));
  clear_ = button(QT_TR_NOOP("Clear Decision"),
                  QT_TR_NOOP("Forget your decision: ICP's and RANSAC's verdicts apply again"));
  reverify_ = button(QT_TR_NOOP("Re-verify (ICP)"),
                     QT_TR_NOOP("Run ICP again on the selected loops with the current parameters"));
  reverify_->setObjectName(QStringLiteral("reverifyLoop"));
  manual_ = button(QT_TR_NOOP("Add Manual Loop…"),
                   QT_TR_NOOP("Add a loop between two keyframes, verified by ICP from their "
                              "current relative pose"));
  pick_ = button(QT_TR_NOOP("Pick Manual Loop in Viewport"),
                 QT_TR_NOOP("Click two keyframes on the trajectories in the viewport; their "
                            "submaps are shown before ICP, then the loop is added"));
  pick_->setObjectName(QStringLiteral("pickManualLoop"));
  reject_->setObjectName(QStringLiteral("rejectLoop"));
  accept_->setObjectName(QStringLiteral("acceptLoop"));
  auto* filters = new QHBoxLayout;
  filters->addWidget(status_);
  filters->addWidget(search_, 1);
  auto* buttons = new QHBoxLayout;
  for (auto* b : {reject_, accept_, clear_, reverify_, pick_, manual_}) buttons->addWidget(b);
  buttons->addStretch();
  auto* keys = new QLabel;
  texts_.set(keys, "text",
             QT_TR_NOOP("Keys: A accept, R reject, U clear, J / K next / previous, Enter show "
                        "the pair"));
  keys->setObjectName(QStringLiteral("loopKeys"));
  keys->setWordWrap(true);
  keys->setEnabled(false);  // drawn as a quiet hint
  table_->installEventFilter(this);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(filters);
  layout->addWidget(table_, 1);
  layout->addLayout(buttons);
  layout->addWidget(keys);
  connect(status_, &QComboBox::currentIndexChanged, this, &LoopsPanel::refill);
  connect(search_, &QLineEdit::textChanged, this, &LoopsPanel::refill);
  connect(reject_, &QPushButton::clicked, this, &LoopsPanel::rejectSelected);
  connect(accept_, &QPushButton::clicked, this, &LoopsPanel::acceptSelected);
  connect(clear_, &QPushButton::clicked, this, &LoopsPanel::clearSelected);
  connect(reverify_, &QPushButton::clicked, this, &LoopsPanel::reverifySelected);
  connect(manual_, &QPushButton::clicked, this, &LoopsPanel::openManualLoopDialog);
  connect(pick_, &QPushButton::clicked, this, &LoopsPanel::pickManualLoopRequested);
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
    if (const int loop = loopAtRow(row); loop >= 0) Q_EMIT showLoopSubmaps(loop, true);
  });
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) {
    if (refilling_ || !snapshot_) return;
    if (const int loop = loopAtRow(row); loop >= 0)
      focus_ = loopDecision(*snapshot_, size_t(loop), project::LoopVerdict::Accept);
  });
}

void LoopsPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    texts_.retranslate();
    refill();  // status and reason texts; the current loop is kept by its identity
  }
  QWidget::changeEvent(event);
}

int LoopsPanel::currentLoop() const {
  return loopAtRow(table_->currentRow());
}

bool LoopsPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == table_ && event->type() == QEvent::KeyPress) {
    const auto* key = static_cast<QKeyEvent*>(event);
    if (key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))
      return QWidget::eventFilter(watched, event);
    if (reviewKey(key->key())) return true;
  }
  return QWidget::eventFilter(watched, event);
}

bool LoopsPanel::reviewKey(int key) {
  switch (key) {
    case Qt::Key_A:
    case Qt::Key_R: {
      const int row = table_->currentRow();
      if (row < 0) return true;
      selectOnly(row);  // the key decides on the current loop, not a stale multi-selection
      const int next = loopAtRow(row + 1);
      decide(key == Qt::Key_A ? project::LoopVerdict::Accept : project::LoopVerdict::Reject,
             key == Qt::Key_A ? tr("Accept") : tr("Reject"));
      // Move on; a refill (now or when the recomputation ends) keeps that loop current.
      if (next >= 0 && snapshot_) {
        focus_ = loopDecision(*snapshot_, size_t(next), project::LoopVerdict::Accept);
        selectOnly(rowOfFocus());
      }
      return true;
    }
    case Qt::Key_U:
      if (table_->currentRow() >= 0) selectOnly(table_->currentRow());
      clearSelected();
      return true;
    case Qt::Key_J:
      moveCurrent(+1);
      return true;
    case Qt::Key_K:
      moveCurrent(-1);
      return true;
    case Qt::Key_Return:
    case Qt::Key_Enter:
      if (const int loop = currentLoop(); loop >= 0) Q_EMIT showLoopSubmaps(loop, true);
      return true;
    default:
      return false;
  }
}

void LoopsPanel::moveCurrent(int step) {
  if (table_->rowCount() == 0) return;
  const int row = table_->currentRow() < 0 ? 0 : table_->currentRow() + step;
  selectOnly(row);
}

void LoopsPanel::selectOnly(int row) {
  if (row < 0 || table_->rowCount() == 0) return;
  row = std::min(row, table_->rowCount() - 1);
  table_->clearSelection();
  table_->setCurrentCell(row, 0);
  table_->selectRow(row);
  table_->scrollToItem(table_->item(row, 0));
}

int LoopsPanel::rowOfFocus() const {
  if (!focus_ || !snapshot_) return -1;
  for (int r = 0; r < int(rows_.size()); ++r)
    if (loopDecision(*snapshot_, size_t(rows_[size_t(r)]), focus_->verdict).sameLoop(*focus_))
      return r;
  return -1;
}

void LoopsPanel::setSnapshot(std::shared_ptr<const RunSnapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  refill();
}

void LoopsPanel::setFilter(int status_index, const QString& text) {
  status_->setCurrentIndex(status_index);
  search_->setText(text);
  refill();
}

int LoopsPanel::visibleRows() const {
  return table_->rowCount();
}

int LoopsPanel::loopAtRow(int row) const {
  return row >= 0 && row < int(rows_.size()) ? rows_[size_t(row)] : -1;
}

void LoopsPanel::refill() {
  refilling_ = true;
  table_->setRowCount(0);
  rows_.clear();
  if (!snapshot_) {
    refilling_ = false;
    return;
  }
  const auto& s = *snapshot_;
  const int filter = status_->currentIndex();
  const QString text = search_->text();
  for (size_t i = 0; i < s.loops.size(); ++i) {
    const auto& l = s.loops[i];
    const bool keep = filter == All || (filter == Accepted && l.accepted) ||
                      (filter == Rejected && !l.accepted) ||
                      (filter == Inter && l.kind == graph::LoopKind::Inter) ||
                      (filter == Intra && l.kind == graph::LoopKind::Intra) ||
                      (filter == Manual && l.manual) ||
                      (filter == UserDecided && (l.forced || l.reason == "rejected by the user"));
    if (!keep) continue;
    const QStringList cells = loopRow(s, i);
    if (!text.isEmpty() && !cells.join(' ').contains(text, Qt::CaseInsensitive)) continue;
    const int row = table_->rowCount();
    table_->insertRow(row);
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (!l.accepted) item->setForeground(QColor(200, 70, 60));
      table_->setItem(row, c, item);
    }
    table_->item(row, 0)->setToolTip(loopAbsoluteTimes(s, i));
    rows_.push_back(int(i));
  }
  table_->resizeColumnsToContents();
  refilling_ = false;
  if (const int row = rowOfFocus(); row >= 0) selectOnly(row);
}

std::vector<int> LoopsPanel::selectedLoops() const {
  std::set<int> rows;
  for (const auto* item : table_->selectedItems()) rows.insert(item->row());
  std::vector<int> loops;
  for (int r : rows)
    if (const int l = loopAtRow(r); l >= 0) loops.push_back(l);
  return loops;
}

void LoopsPanel::decide(project::LoopVerdict verdict, const QString& verb) {
  if (!snapshot_) return;
  const auto loops = selectedLoops();
  if (loops.empty()) return;
  // Several loops at once are one undo step.
  project::Project after = document_->project();
  for (int i : loops) {
    const auto d = loopDecision(*snapshot_, size_t(i), verdict);
    std::erase_if(after.loop_decisions, [&](const auto& x) { return x.sameLoop(d); });
    after.loop_decisions.push_back(d);  // rejecting a manual loop removes it
  }
  const QString what =
      loops.size() == 1 ? loopName(*snapshot_, size_t(loops[0])) : tr("%1 loops").arg(loops.size());
  document_->applyEdit(after, ProjectChange::Loops, pipeline::Stage::SceneGraph,
                       QStringLiteral("%1 %2").arg(verb, what));
}

void LoopsPanel::rejectSelected() {
  decide(project::LoopVerdict::Reject, tr("Reject"));
}

void LoopsPanel::acceptSelected() {
  decide(project::LoopVerdict::Accept, tr("Accept"));
}

void LoopsPanel::clearSelected() {
  if (!snapshot_) return;
  const auto loops = selectedLoops();
  project::Project after = document_->project();
  for (int i : loops) {
    const auto d = loopDecision(*snapshot_, size_t(i), project::LoopVerdict::Reject);
    std::erase_if(after.loop_decisions, [&](const auto& x) { return x.sameLoop(d); });
  }
  if (after.loop_decisions.size() == document_->project().loop_decisions.size()) return;
  document_->applyEdit(after, ProjectChange::Loops, pipeline::Stage::SceneGraph,
                       tr("Clear the decision on %n loop(s)", nullptr, int(loops.size())));
}

void LoopsPanel::reverifySelected() {
  if (!controller_) return;
  const auto loops = selectedLoops();
  std::vector<size_t> indices(loops.begin(), loops.end());
  controller_->reverifyLoops(indices);
}

void LoopsPanel::addManualLoop(size_t kf_a, size_t kf_b) {
  if (!controller_ || !snapshot_ || kf_a >= snapshot_->keyframes.size() ||
      kf_b >= snapshot_->keyframes.size())
    return;
  const auto& a = snapshot_->keyframes[kf_a];
  const auto& b = snapshot_->keyframes[kf_b];
  project::LoopDecision d;
  d.session_a = snapshot_->session_ids[size_t(a.session)];
  d.session_b = snapshot_->session_ids[size_t(b.session)];
  d.time_a = a.t_s, d.time_b = b.t_s;
  d.verdict = project::LoopVerdict::AddManual;
  d.T_a_b = controller_->currentRelativePose(kf_a, kf_b).matrix();
  d.note = "added in the loop review";
  document_->setLoopDecision(d, tr("Add manual loop %1 ↔ %2")
                                    .arg(sessionTime(*snapshot_, a.session, a.t_s),
                                         sessionTime(*snapshot_, b.session, b.t_s)));
}

// Two keyframe pickers: session, then the keyframe by time.
void LoopsPanel::openManualLoopDialog() {
  if (!snapshot_ || snapshot_->keyframes.empty()) return;
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Add Manual Loop"));
  auto* form = new QFormLayout(&dialog);
  auto make_picker = [&](QComboBox*& session, QComboBox*& keyframe) {
    session = new QComboBox;
    keyframe = new QComboBox;
    for (const auto& name : snapshot_->session_names) session->addItem(name);
    auto fill = [this, session, keyframe] {
      keyframe->clear();
      for (size_t k = 0; k < snapshot_->keyframes.size(); ++k)
        if (snapshot_->keyframes[k].session == session->currentIndex())
          keyframe->addItem(
              sessionTime(*snapshot_, session->currentIndex(), snapshot_->keyframes[k].t_s),
              qulonglong(k));
    };
    connect(session, &QComboBox::currentIndexChanged, &dialog, fill);
    fill();
  };
  QComboBox *session_a, *kf_a, *session_b, *kf_b;
  make_picker(session_a, kf_a);
  make_picker(session_b, kf_b);
  form->addRow(tr("First session"), session_a);
  form->addRow(tr("First keyframe"), kf_a);
  form->addRow(tr("Second session"), session_b);
  form->addRow(tr("Second keyframe"), kf_b);
  auto* box = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  form->addRow(box);
  connect(box, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(box, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted || kf_a->currentIndex() < 0 || kf_b->currentIndex() < 0)
    return;
  addManualLoop(size_t(kf_a->currentData().toULongLong()),
                size_t(kf_b->currentData().toULongLong()));
}

}  // namespace ui
}  // namespace umf
