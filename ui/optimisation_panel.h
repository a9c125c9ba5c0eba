#pragma once
// The optimisation panel: run the scene graph, the RTK alignment and the coarse stage; step
// the fine stage one iteration at a time or run it to convergence; reset to an earlier stage.
// A table and a curve of the metrics after every step (cost, mean plane thickness, ATE when
// the truth is known, overlap), and the stage parameters, editable with validation and
// tooltips (every edit is an undoable decision that invalidates its stage onwards).
#include <QWidget>
#include <map>
#include <memory>

#include "ui/pipeline_controller.h"
#include "widgets/retranslator.h"

class QAbstractSpinBox;
class QBoxLayout;
class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace umf {
namespace widgets {
class SeriesPlot;
}
namespace ui {

class ProjectDocument;

class OptimisationPanel : public QWidget {
  Q_OBJECT
 public:
  OptimisationPanel(ProjectDocument* document, PipelineController* controller,
                    QWidget* parent = nullptr);
  void setSnapshot(std::shared_ptr<const RunSnapshot> snapshot);
  void refreshHistory();
  /// Shows the project's parameter values (after open, undo, redo).
  void refreshParameters();
  QTableWidget* metricsTable() const { return metrics_; }
  widgets::SeriesPlot* curve() const { return curve_; }
  widgets::SeriesPlot* ateCurve() const { return ate_curve_; }
  QWidget* parameterEditor(const QString& group, const QString& name) const;
  void setBusy(bool busy);
  /// The hint under the stage buttons: the state reached and the next action.
  QString hintText() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  QWidget* makeParameterForm();
  void showHint();
  ProjectDocument* document_;
  PipelineController* controller_;
  QLabel* status_ = nullptr;
  std::shared_ptr<const RunSnapshot> snapshot_;
  bool busy_ = false;
  std::map<QString, QPushButton*> buttons_;
  QComboBox* reset_stage_ = nullptr;
  QTableWidget* metrics_ = nullptr;
  QBoxLayout* curves_ = nullptr;
  widgets::SeriesPlot* curve_ = nullptr;      ///< plane thickness per step
  widgets::SeriesPlot* ate_curve_ = nullptr;  ///< ATE per step, when the truth is known
  std::map<QString, QWidget*> editors_;       ///< "group.name" -> spin box or check box
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
