#include "ui/optimisation_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "pipeline/parameters.h"
#include "ui/parameter_labels.h"
#include "ui/project_document.h"
#include "widgets/series_plot.h"

namespace umf {
namespace ui {
namespace {
using pipeline::Stage;

QString number(double v, int decimals, double scale = 1.0) {
  return std::isnan(v) ? QStringLiteral("—") : QString::number(v * scale, 'f', decimals);
}

QString key(const pipeline::ParameterSpec& s) {
  return QString::fromStdString(s.group + "." + s.name);
}
}  // namespace

OptimisationPanel::OptimisationPanel(ProjectDocument* document, PipelineController* controller,
                                     QWidget* parent)
    : QWidget(parent), document_(document), controller_(controller) {
  setObjectName(QStringLiteral("optimisationPanel"));
  status_ = new QLabel;
  status_->setObjectName(QStringLiteral("stageHint"));
  status_->setWordWrap(true);
  auto* grid = new QGridLayout;
  auto add_button = [&](const QString& id, const char* text, const char* tip, int row, int col,
                        auto slot) {
    auto* b = new QPushButton;
    b->setObjectName(id);
    texts_.set(b, "text", text);
    texts_.set(b, "toolTip", tip);
    connect(b, &QPushButton::clicked, this, slot);
    grid->addWidget(b, row, col);
    buttons_[id] = b;
  };
  add_button(QStringLiteral("runSceneGraph"), QT_TR_NOOP("1. Scene Graph"),
             QT_TR_NOOP("Keyframes, BTC place recognition, ICP-verified loops, session graph"), 0,
             0, [this] { controller_->runStage(Stage::SceneGraph); });
  add_button(QStringLiteral("runRtk"), QT_TR_NOOP("2. RTK Alignment"),
             QT_TR_NOOP("Clock offset by DTW, local GP with uncertainty, RTK-to-scene transform"),
             0, 1, [this] { controller_->runStage(Stage::Rtk); });
  add_button(QStringLiteral("runCoarse"), QT_TR_NOOP("3. Coarse"),
             QT_TR_NOOP("Pose graph: odometry, loops and RTK, each weighted by its uncertainty"), 0,
             2, [this] { controller_->runStage(Stage::Coarse); });
  add_button(QStringLiteral("stepFine"), QT_TR_NOOP("4. Fine: One Step"),
             QT_TR_NOOP("One plane re-association iteration (with a tighter planarity test)"), 1, 0,
             [this] { controller_->stepFine(); });
  add_button(QStringLiteral("runFine"), QT_TR_NOOP("Fine: To Convergence"),
             QT_TR_NOOP("Iterate the fine stage until the map stops getting sharper"), 1, 1,
             [this] { controller_->runStage(Stage::Fine); });
  reset_stage_ = new QComboBox;
  reset_stage_->setObjectName(QStringLiteral("resetStage"));
  for (Stage s : {Stage::Import, Stage::SceneGraph, Stage::Rtk, Stage::Coarse})
    reset_stage_->addItem(QString(), int(s));
  texts_.add(reset_stage_, [this] {
    for (int i = 0; i < reset_stage_->count(); ++i)
      reset_stage_->setItemText(
          i, tr("Reset to %1")
                 .arg(PipelineController::stageTitle(Stage(reset_stage_->itemData(i).toInt()))));
  });
  texts_.set(reset_stage_, "toolTip", QT_TR_NOOP("Discard every result after the chosen stage"));
  add_button(QStringLiteral("reset"), QT_TR_NOOP("Reset"),
             QT_TR_NOOP("Discard the results after that stage"), 1, 2,
             [this] { controller_->resetTo(Stage(reset_stage_->currentData().toInt())); });
  grid->addWidget(reset_stage_, 2, 2);

  metrics_ = new QTableWidget;
  metrics_->setObjectName(QStringLiteral("metricsTable"));
  metrics_->setColumnCount(8);
  texts_.add(metrics_, [this] {
    metrics_->setHorizontalHeaderLabels(
        {tr("Step"), tr("Loops ✓ / ✗"), tr("Cost"), tr("Plane thickness (mm)"), tr("ATE (m)"),
         tr("ATE aligned (m)"), tr("Overlap |dz| 95 % (m)"), tr("Checkpoints RMSE_V (m)")});
  });
  metrics_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  metrics_->verticalHeader()->setVisible(false);
  metrics_->horizontalHeader()->setStretchLastSection(true);
  curve_ = new widgets::SeriesPlot;
  curve_->setObjectName(QStringLiteral("metricsCurve"));
  curve_->setIntegerX(true);
  ate_curve_ = new widgets::SeriesPlot;
  ate_curve_->setObjectName(QStringLiteral("ateCurve"));
  ate_curve_->setIntegerX(true);

  auto* tabs = new QTabWidget;
  auto* results = new QWidget;
  auto* results_layout = new QVBoxLayout(results);
  results_layout->setContentsMargins(0, 0, 0, 0);
  results_layout->addWidget(metrics_, 1);
  curves_ = new QBoxLayout(QBoxLayout::LeftToRight);
  curves_->addWidget(curve_, 1);
  curves_->addWidget(ate_curve_, 1);
  results_layout->addLayout(curves_, 1);
  tabs->addTab(results, QString());
  tabs->addTab(makeParameterForm(), QString());
  texts_.add(tabs, [tabs] {
    tabs->setTabText(0, tr("Results"));
    tabs->setTabText(1, tr("Parameters"));
  });

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(grid);
  layout->addWidget(status_);
  layout->addWidget(tabs, 1);
  connect(document_, &ProjectDocument::changed, this,
          [this](ProjectChange change, Stage, const QString&) {
            if (change == ProjectChange::Parameters) refreshParameters();
          });
  setBusy(false);
  refreshHistory();
}

void OptimisationPanel::changeEvent(QEvent* event) {
  if (event->type() == QEvent::LanguageChange) {
    texts_.retranslate();
    showHint();
    refreshHistory();  // chart titles
  }
  QWidget::changeEvent(event);
}

QWidget* OptimisationPanel::makeParameterForm() {
  auto* inner = new QWidget;
  auto* outer = new QVBoxLayout(inner);
  std::map<std::string, QFormLayout*> groups;
  const std::map<std::string, const char*> titles = {{"scene_graph", QT_TR_NOOP("Scene graph")},
                                                     {"rtk", QT_TR_NOOP("RTK alignment")},
                                                     {"coarse", QT_TR_NOOP("Coarse")},
                                                     {"fine", QT_TR_NOOP("Fine")}};
  for (const auto& spec : pipeline::parameterSpecs()) {
    if (!groups.count(spec.group)) {
      auto* box = new QGroupBox(QString::fromStdString(spec.group));
      if (titles.count(spec.group)) texts_.set(box, "title", titles.at(spec.group));
      groups[spec.group] = new QFormLayout(box);
      outer->addWidget(box);
    }
    const QString group = QString::fromStdString(spec.group);
    const QString name = QString::fromStdString(spec.name);
    QWidget* editor = nullptr;
    if (spec.flag) {
      auto* check = new QCheckBox;
      connect(check, &QCheckBox::toggled, this, [this, group, name](bool on) {
        document_->setParameter(group, name, on ? 1.0 : 0.0, true);
      });
      editor = check;
    } else if (spec.integer) {
      auto* spin = new QSpinBox;
      spin->setRange(int(spec.min), int(spec.max));
      connect(spin, &QSpinBox::editingFinished, this, [this, spin, group, name] {
        document_->setParameter(group, name, spin->value(), false);
      });
      editor = spin;
    } else {
      auto* spin = new QDoubleSpinBox;
      spin->setDecimals(3);
      spin->setRange(spec.min, spec.max);  // out-of-range values cannot be typed
      spin->setSingleStep(std::max(0.001, (spec.max - spec.min) / 200.0));
      if (!spec.unit.empty())
        spin->setSuffix(QStringLiteral(" ") + QString::fromStdString(spec.unit));
      connect(spin, &QDoubleSpinBox::editingFinished, this, [this, spin, group, name] {
        document_->setParameter(group, name, spin->value(), false);
      });
      editor = spin;
    }
    editor->setObjectName(QStringLiteral("param_") + group + QStringLiteral("_") + name);
    auto* label = new QLabel(parameterLabel(spec));
    // The registry's specs live as long as the program: the retranslation may keep a pointer.
    texts_.add(editor, [editor, label, spec = &spec] {
      label->setText(parameterLabel(*spec));
      const double min = spec->min, max = spec->max;
      const auto stage = spec->stage;
      editor->setToolTip(parameterHelp(*spec) +
                         tr("\nRange %1 … %2; changing it redoes the %3 onwards.")
                             .arg(min)
                             .arg(max)
                             .arg(PipelineController::stageTitle(stage)));
      label->setToolTip(editor->toolTip());
    });
    groups[spec.group]->addRow(label, editor);
    editors_[key(spec)] = editor;
  }
  outer->addStretch();
  auto* scroll = new QScrollArea;
  scroll->setWidget(inner);
  scroll->setWidgetResizable(true);
  refreshParameters();
  return scroll;
}

QWidget* OptimisationPanel::parameterEditor(const QString& group, const QString& name) const {
  const auto it = editors_.find(group + QStringLiteral(".") + name);
  return it == editors_.end() ? nullptr : it->second;
}

void OptimisationPanel::refreshParameters() {
  pipeline::RunOptions options;
  const auto applied = pipeline::applyParameters(document_->project().parameters, options);
  (void)applied;  // a bad value was reported when the project was opened; defaults show
  for (const auto& spec : pipeline::parameterSpecs()) {
    QWidget* editor = editors_[key(spec)];
    const double value = pipeline::parameterValue(spec, options);
    const QSignalBlocker block(editor);
    if (auto* check = qobject_cast<QCheckBox*>(editor)) check->setChecked(value != 0.0);
    if (auto* spin = qobject_cast<QSpinBox*>(editor)) spin->setValue(int(value));
    if (auto* spin = qobject_cast<QDoubleSpinBox*>(editor)) spin->setValue(value);
  }
}

void OptimisationPanel::resizeEvent(QResizeEvent* event) {
  // Side by side where both charts fit at their readable size, else one above the other.
  const int side_by_side = curve_->minimumWidth() + ate_curve_->minimumWidth() + 24;
  curves_->setDirection(width() >= side_by_side ? QBoxLayout::LeftToRight
                                                : QBoxLayout::TopToBottom);
  QWidget::resizeEvent(event);
}

void OptimisationPanel::setBusy(bool busy) {
  busy_ = busy;
  for (auto& [id, button] : buttons_) button->setEnabled(!busy && controller_->workspace());
  reset_stage_->setEnabled(!busy && controller_->workspace());
  showHint();
}

void OptimisationPanel::setSnapshot(std::shared_ptr<const RunSnapshot> snapshot) {
  snapshot_ = std::move(snapshot);
  showHint();
}

void OptimisationPanel::showHint() {
  status_->setText(hintText());
}

// What has been reached, what each scene's optimisation did, and what to do next.
QString OptimisationPanel::hintText() const {
  if (!controller_->workspace()) return tr("Open a project, then run the stages in order.");
  const QString running =
      busy_ ? tr("<br><i>A step is running: its results appear when it ends; Cancel (status "
                 "bar) keeps the results so far.</i>")
            : QString();
  if (!snapshot_)
    return tr("Project open: %n session(s). <b>Next:</b> 1. Scene Graph.", nullptr,
              int(controller_->workspace()->sessions.size())) +
           running;
  const auto& s = *snapshot_;
  QString text = tr("Reached: <b>%1</b>.").arg(PipelineController::stageTitle(s.reached));
  if (s.reached == Stage::Fine)
    text += s.fine_done ? tr(" The fine stage has converged.") : tr(" More fine steps possible.");
  for (const auto& scene : s.scenes) {
    if (scene.coarse.ok)
      text += tr("<br>scene %1: coarse cost %2 → %3 in %4 iterations")
                  .arg(scene.id)
                  .arg(scene.coarse.cost_before, 0, 'g', 4)
                  .arg(scene.coarse.cost_after, 0, 'g', 4)
                  .arg(scene.coarse.iterations);
    if (!scene.fine.empty())
      text += tr("; fine: %1 steps, %2 planes, last: %3")
                  .arg(scene.fine.size())
                  .arg(scene.fine.back().planes)
                  .arg(QString::fromStdString(scene.fine.back().message).left(80));
  }
  const auto flagged = std::count_if(s.session_flags.begin(), s.session_flags.end(),
                                     [](const auto& flags) { return !flags.empty(); });
  if (flagged > 0)
    text +=
        tr("<br><b>%n session(s) flagged</b>: read why in the Sessions dock before "
           "trusting the map.",
           nullptr, int(flagged));
  QString next;
  switch (s.reached) {
    case Stage::Import:
      next = tr("1. Scene Graph.");
      break;
    case Stage::SceneGraph:
      next = tr("review the loops (Loop review), then 2. RTK Alignment.");
      break;
    case Stage::Rtk:
      next = tr("check the clock offsets (RTK alignment), then 3. Coarse.");
      break;
    case Stage::Coarse:
      next = tr("4. Fine: One Step, or Fine: To Convergence.");
      break;
    case Stage::Fine:
    case Stage::Export:
      next = s.fine_done ? tr("check Overlap QA and Checkpoints, then File → Export Map and "
                              "Trajectories and File → Export Accuracy Report.")
                         : tr("another fine step, or Fine: To Convergence.");
      break;
  }
  return text + tr("<br><b>Next:</b> %1").arg(next) + running;
}

void OptimisationPanel::refreshHistory() {
  const auto& history = controller_->history();
  metrics_->setRowCount(int(history.size()));
  QVector<QPointF> thickness, ate;
  for (int r = 0; r < int(history.size()); ++r) {
    const auto& m = history[size_t(r)];
    const QStringList cells = {
        m.label,
        QStringLiteral("%1 / %2").arg(m.loops_accepted).arg(m.loops_rejected),
        number(m.cost, 1),
        number(m.thickness_m, 1, 1000.0),
        number(m.ate_m, 3),
        number(m.ate_aligned_m, 3),
        number(m.overlap_p95_m, 3),
        number(m.checkpoint_rmse_v_m, 3)};
    for (int c = 0; c < cells.size(); ++c) metrics_->setItem(r, c, new QTableWidgetItem(cells[c]));
    if (!std::isnan(m.thickness_m)) thickness.append(QPointF(r + 1, m.thickness_m * 1000.0));
    if (!std::isnan(m.ate_m)) ate.append(QPointF(r + 1, m.ate_m * 100.0));
  }
  metrics_->resizeColumnsToContents();
  metrics_->setColumnWidth(0, std::min(metrics_->columnWidth(0), 220));  // long decision names
  if (!history.empty()) metrics_->scrollToBottom();
  curve_->clear();
  curve_->setTitles(tr("Map sharpness"), tr("step"), tr("plane thickness (mm)"));
  curve_->addLine(tr("thickness"), thickness, QColor(0, 130, 200), 2.0);
  curve_->addScatter(tr("after the step"), thickness, QColor(0, 130, 200), 7.0);
  ate_curve_->clear();
  ate_curve_->setTitles(tr("Accuracy against the truth"), tr("step"), tr("ATE (cm)"));
  if (!ate.isEmpty()) {
    ate_curve_->addLine(tr("ATE"), ate, QColor(230, 25, 75), 2.0);
    ate_curve_->addScatter(tr("after the step"), ate, QColor(230, 25, 75), 7.0);
  }
}

}  // namespace ui
}  // namespace umf
