#pragma once
// Loop review: every loop in a filterable table (status, kind, session, free text); reject,
// accept, forget the decision, re-verify, or add a manual loop between two keyframes. Every
// decision goes through the project document's undo stack; the controller recomputes what
// it invalidates. Keyboard review in the table: A accept, R reject (both move on to the next
// loop), U clear the decision, J / K next / previous loop, Enter shows the pair in the viewport.
// The current loop stays current when a recomputation refills the table.
#include <QWidget>
#include <memory>
#include <optional>

#include "ui/pipeline_controller.h"
#include "widgets/retranslator.h"

class QComboBox;
class QLineEdit;
class QPushButton;
class QTableWidget;

namespace umf {
namespace ui {

class ProjectDocument;

class LoopsPanel : public QWidget {
  Q_OBJECT
 public:
  LoopsPanel(ProjectDocument* document, PipelineController* controller, QWidget* parent = nullptr);
  void setSnapshot(std::shared_ptr<const RunSnapshot> snapshot);
  QTableWidget* table() const { return table_; }
  int visibleRows() const;
  /// The loop index shown in a table row, or -1.
  int loopAtRow(int row) const;
  void setFilter(int status_index, const QString& text);
  /// The loop index of the table's current row, or -1.
  int currentLoop() const;

  /// Decisions on the loops selected in the table (or on `loop` when given).
  void rejectSelected();
  void acceptSelected();
  void clearSelected();
  void reverifySelected();
  /// Adds a manual loop between two keyframes; the guess is their current relative pose.
  void addManualLoop(size_t keyframe_a, size_t keyframe_b);

 Q_SIGNALS:
  void showLoopSubmaps(int index, bool after_icp);
  /// The user wants to pick a manual loop's two keyframes in the viewport.
  void pickManualLoopRequested();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void refill();
  bool reviewKey(int key);
  void moveCurrent(int step);
  /// Makes `row` the current and only selected row (clamped; nothing when the table is empty).
  void selectOnly(int row);
  /// The row showing the loop `focus_` identifies, or -1.
  int rowOfFocus() const;
  std::vector<int> selectedLoops() const;
  void decide(project::LoopVerdict verdict, const QString& verb);
  void openManualLoopDialog();

  ProjectDocument* document_;
  PipelineController* controller_;
  std::shared_ptr<const RunSnapshot> snapshot_;
  QComboBox* status_ = nullptr;
  QLineEdit* search_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* reject_ = nullptr;
  QPushButton* accept_ = nullptr;
  QPushButton* clear_ = nullptr;
  QPushButton* reverify_ = nullptr;
  QPushButton* manual_ = nullptr;
  QPushButton* pick_ = nullptr;
  std::vector<int> rows_;  ///< loop index per table row
  /// The current loop, by identity (session ids and times), across refills.
  std::optional<project::LoopDecision> focus_;
  bool refilling_ = false;
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
