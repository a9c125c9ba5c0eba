#pragma once
// The RTK panel: for the chosen session, the two displacement sequences of the start-up
// window before and after the clock correction (with Δt), and the local GP per axis: RTK
// samples, predictive mean and ±2σ band over time, dropouts shaded.
#include <QWidget>
#include <memory>

#include "pipeline/workspace.h"
#include "widgets/retranslator.h"

class QComboBox;
class QLabel;

namespace umf {
namespace widgets {
class SeriesPlot;
}
namespace ui {

class RtkPanel : public QWidget {
  Q_OBJECT
 public:
  explicit RtkPanel(QWidget* parent = nullptr);
  void setWorkspace(std::shared_ptr<const pipeline::Workspace> workspace);
  void showSession(int index);
  widgets::SeriesPlot* alignmentPlot() const { return alignment_; }
  widgets::SeriesPlot* gpPlot() const { return gp_; }

 protected:
  void changeEvent(QEvent* event) override;

 private:
  std::shared_ptr<const pipeline::Workspace> workspace_;
  QComboBox* session_ = nullptr;
  QComboBox* axis_ = nullptr;
  QLabel* summary_ = nullptr;
  widgets::SeriesPlot* alignment_ = nullptr;
  widgets::SeriesPlot* gp_ = nullptr;
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
