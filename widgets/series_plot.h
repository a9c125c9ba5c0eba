#pragma once
// A small Qt Charts plot for time series: lines, scatter points, a shaded ±band around a
// line, and shaded time intervals (e.g. RTK dropouts). Plain data in; knows nothing of the
// application. Used for the DTW displacement sequences and the GP uncertainty band.
#include <QChartView>
#include <QColor>
#include <QPointF>
#include <QString>
#include <QVector>
#include <utility>

namespace umf {
namespace widgets {

class SeriesPlot : public QChartView {
  Q_OBJECT
 public:
  explicit SeriesPlot(QWidget* parent = nullptr);

  void clear();
  void setTitles(const QString& title, const QString& x_label, const QString& y_label);
  void addLine(const QString& name, const QVector<QPointF>& points, const QColor& color,
               qreal width = 1.5);
  void addScatter(const QString& name, const QVector<QPointF>& points, const QColor& color,
                  qreal size = 5.0);
  /// A filled band between lower and upper (same x values).
  void addBand(const QString& name, const QVector<QPointF>& lower, const QVector<QPointF>& upper,
               const QColor& color);
  /// Vertical shaded spans [x0, x1].
  void addSpans(const QString& name, const QVector<std::pair<qreal, qreal>>& spans,
                const QColor& color);
  int seriesCount() const;
  /// Whole-number x ticks (steps, iterations) instead of fractional ones.
  void setIntegerX(bool on);

 private:
  void applyIntegerX();
  bool integer_x_ = false;
};

}  // namespace widgets
}  // namespace umf
