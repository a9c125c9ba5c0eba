#pragma once
// Checkpoints (ground control): the map against the project's surveyed checkpoints after the
// last step and before it. Per checkpoint the map's height there minus the checkpoint's (dz),
// the horizontal offset of roof corners, the map points used; above the table the ASPRS
// Edition 2 figures (RMSE_V, RMSE_H, RMSE_3D, mean error, counts) and their warnings. The
// checkpoints are imported from a CSV (docs/session-format.md, "Checkpoints"); the viewport shows
// them as markers coloured by dz on request.
#include <QWidget>
#include <memory>

#include "ui/pipeline_controller.h"
#include "widgets/point_cloud_viewport.h"
#include "widgets/retranslator.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace umf {
namespace ui {

class CheckpointsPanel : public QWidget {
  Q_OBJECT
 public:
  enum Column { Id, Kind, Points, Dz, DzBefore, DEast, DNorth, SigmaV, ColumnCount };

  explicit CheckpointsPanel(QWidget* parent = nullptr);
  void setSnapshot(std::shared_ptr<const RunSnapshot> snapshot);
  /// The checkpoints file in use (empty: none) and why it could not be read (empty: it could).
  void setSource(const QString& path, size_t count, const QString& error);
  QTableWidget* table() const { return table_; }
  QLabel* summary() const { return summary_; }
  bool markersShown() const;
  /// The accuracy class the figures are tested against (m; 0: none), as the project holds it.
  void setAccuracyClass(double rmse_v_m, double rmse_h_m);

  /// The colour of a dz: blue (map below the checkpoint) – white – red (above), ±kRangeM.
  static QColor dzColor(double dz_m);
  static constexpr double kRangeM = 0.10;

 Q_SIGNALS:
  void importRequested();
  void markersToggled(bool shown);
  /// The user chose an accuracy class (m; 0: none).
  void accuracyClassChanged(double rmse_v_m, double rmse_h_m);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  void refill();
  void showSource();
  QString verdictText() const;
  std::shared_ptr<const RunSnapshot> snapshot_;
  QString source_path_, source_error_;
  size_t source_count_ = 0;
  QLabel* source_ = nullptr;
  QLabel* summary_ = nullptr;
  QTableWidget* table_ = nullptr;
  QPushButton* import_ = nullptr;
  QCheckBox* markers_ = nullptr;
  QDoubleSpinBox* class_v_ = nullptr;
  QDoubleSpinBox* class_h_ = nullptr;
  widgets::Retranslator texts_{&staticMetaObject};
};

/// The report's checkpoints as viewport markers: coloured by dz (grey: not covered), labelled
/// with id and dz.
std::vector<widgets::Marker> checkpointMarkers(const eval::CheckpointReport& report);

/// "RMSE_V 0.023 m over 37 (mean +0.009 m) · RMSE_H … · RMSE_3D …": the figures in one line.
QString checkpointFiguresText(const eval::AccuracyFigures& figures);

}  // namespace ui
}  // namespace umf
