#pragma once
// Overlap QA: per session pair the overlap area, the plane-to-plane separation (mean, 95 %),
// the DSM height difference (mean, 95 % of |dz|) and the regions over the tolerance, after the
// last step or before it; the selected pair's difference raster as an image (blue: first
// session lower, red: higher), draped over the map in the viewport on request; the table
// exportable as CSV.
#include <QWidget>
#include <memory>

#include "ui/pipeline_controller.h"
#include "widgets/retranslator.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace umf {
namespace ui {

class OverlapPanel : public QWidget {
  Q_OBJECT
 public:
  explicit OverlapPanel(QWidget* parent = nullptr);
  void setSnapshot(std::shared_ptr<const RunSnapshot> snapshot);
  enum class When { AfterLastStep, BeforeLastStep, BeforeOptimisation };
  /// Which state's QA the panel shows.
  void showWhen(When when);
  void selectPair(int row);
  QTableWidget* pairsTable() const { return pairs_; }
  QTableWidget* flaggedTable() const { return flagged_; }
  QLabel* rasterView() const { return raster_; }
  /// Writes the shown table as CSV; false with the reason on failure.
  bool exportCsv(const QString& path, QString* error) const;
  /// The colour range of the raster, ± metres.
  static constexpr double kRangeM = 0.3;

 Q_SIGNALS:
  /// Drape this pair's difference raster over the map.
  void drapeRequested(const umf::eval::PairOverlap& pair);

 protected:
  void changeEvent(QEvent* event) override;

 private:
  const std::vector<eval::PairOverlap>* shown() const;
  void refill();
  std::shared_ptr<const RunSnapshot> snapshot_;
  When when_state_ = When::AfterLastStep;
  QComboBox* when_ = nullptr;
  QTableWidget* pairs_ = nullptr;
  QTableWidget* flagged_ = nullptr;
  QLabel* raster_ = nullptr;
  QLabel* legend_ = nullptr;
  QPushButton* drape_ = nullptr;
  QPushButton* csv_ = nullptr;
  widgets::Retranslator texts_{&staticMetaObject};
};

}  // namespace ui
}  // namespace umf
