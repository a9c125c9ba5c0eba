#include "series_plot.h"

#include <QAreaSeries>
#include <QChart>
#include <QFont>
#include <QLegendMarker>
#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>
#include <cmath>
#include <limits>

namespace umf {
namespace widgets {

SeriesPlot::SeriesPlot(QWidget* parent) : QChartView(new QChart, parent) {
  setRenderHint(QPainter::Antialiasing);
  chart()->legend()->setAlignment(Qt::AlignBottom);
  QFont legend_font = chart()->legend()->font();
  legend_font.setPointSizeF(legend_font.pointSizeF() * 0.85);
  chart()->legend()->setFont(legend_font);
  chart()->setMargins(QMargins(4, 4, 4, 4));
  // Below this the axis titles, tick labels and legend entries get elided: a panel that has
  // less room scrolls (the application's docks are scroll areas) rather than squeezing it.
  setMinimumSize(380, 300);
}

void SeriesPlot::clear() {
  chart()->removeAllSeries();
  for (auto* axis : chart()->axes()) chart()->removeAxis(axis);
}

void SeriesPlot::setTitles(const QString& title, const QString& x_label, const QString& y_label) {
  chart()->setTitle(title);
  setProperty("xLabel", x_label);
  setProperty("yLabel", y_label);
}

namespace {
void attach(QChart* chart, QAbstractSeries* series, const QString& x_label,
            const QString& y_label) {
  chart->addSeries(series);
  if (chart->axes(Qt::Horizontal).isEmpty()) {
    auto* x = new QValueAxis;
    x->setTitleText(x_label);
    auto* y = new QValueAxis;
    y->setTitleText(y_label);
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
  }
  series->attachAxis(chart->axes(Qt::Horizontal).first());
  series->attachAxis(chart->axes(Qt::Vertical).first());
}

// Grows the axes to cover `points`.
void cover(QChart* chart, const QVector<QPointF>& points) {
  if (points.isEmpty() || chart->axes(Qt::Horizontal).isEmpty()) return;
  auto* x = static_cast<QValueAxis*>(chart->axes(Qt::Horizontal).first());
  auto* y = static_cast<QValueAxis*>(chart->axes(Qt::Vertical).first());
  const bool fresh = x->property("fresh").isNull();
  qreal x0 = fresh ? std::numeric_limits<qreal>::max() : x->min(), x1 = fresh ? -x0 : x->max();
  qreal y0 = fresh ? std::numeric_limits<qreal>::max() : y->min(), y1 = fresh ? -y0 : y->max();
  for (const auto& p : points)
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
    y1 = std::max(y1, p.y());
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  x->setRange(x0, x1);
  y->setRange(y0, y1);
  x->setProperty("fresh", false);
}
}  // namespace

void SeriesPlot::addLine(const QString& name, const QVector<QPointF>& points, const QColor& color,
                         qreal width) {
  auto* series = new QLineSeries;
  series->setName(name);
  series->replace(QList<QPointF>(points.begin(), points.end()));
  QPen pen(color);
  pen.setWidthF(width);
  series->setPen(pen);
  attach(chart(), series, property("xLabel").toString(), property("yLabel").toString());
  cover(chart(), points);
  applyIntegerX();
}

void SeriesPlot::addScatter(const QString& name, const QVector<QPointF>& points,
                            const QColor& color, qreal size) {
  auto* series = new QScatterSeries;
  series->setName(name);
  series->replace(QList<QPointF>(points.begin(), points.end()));
  series->setColor(color);
  series->setBorderColor(color);
  series->setMarkerSize(size);
  attach(chart(), series, property("xLabel").toString(), property("yLabel").toString());
  cover(chart(), points);
  applyIntegerX();
}

void SeriesPlot::addBand(const QString& name, const QVector<QPointF>& lower,
                         const QVector<QPointF>& upper, const QColor& color) {
  auto *lo = new QLineSeries(this), *hi = new QLineSeries(this);
  lo->replace(QList<QPointF>(lower.begin(), lower.end()));
  hi->replace(QList<QPointF>(upper.begin(), upper.end()));
  auto* area = new QAreaSeries(hi, lo);
  area->setName(name);
  QColor fill = color;
  fill.setAlpha(90);
  area->setBrush(fill);
  area->setPen(QPen(color.darker(120), 0.5));
  attach(chart(), area, property("xLabel").toString(), property("yLabel").toString());
  cover(chart(), lower);
  cover(chart(), upper);
}

void SeriesPlot::addSpans(const QString& name, const QVector<std::pair<qreal, qreal>>& spans,
                          const QColor& color) {
  if (spans.isEmpty() || chart()->axes(Qt::Vertical).isEmpty()) return;
  auto* y = static_cast<QValueAxis*>(chart()->axes(Qt::Vertical).first());
  bool first = true;
  for (const auto& [x0, x1] : spans) {
    auto *lo = new QLineSeries(this), *hi = new QLineSeries(this);
    lo->append(x0, y->min()), lo->append(x1, y->min());
    hi->append(x0, y->max()), hi->append(x1, y->max());
    auto* area = new QAreaSeries(hi, lo);
    area->setName(first ? name : QString());
    QColor fill = color;
    fill.setAlpha(60);
    area->setBrush(fill);
    area->setPen(Qt::NoPen);
    attach(chart(), area, property("xLabel").toString(), property("yLabel").toString());
    if (!first) chart()->legend()->markers(area).value(0)->setVisible(false);
    first = false;
  }
}

void SeriesPlot::setIntegerX(bool on) {
  integer_x_ = on;
  applyIntegerX();
}

void SeriesPlot::applyIntegerX() {
  if (!integer_x_ || chart()->axes(Qt::Horizontal).isEmpty()) return;
  auto* x = static_cast<QValueAxis*>(chart()->axes(Qt::Horizontal).first());
  x->setLabelFormat("%d");
  x->setTickType(QValueAxis::TicksDynamic);
  x->setTickAnchor(std::floor(x->min()));
  x->setTickInterval(std::max(1.0, std::ceil((x->max() - x->min()) / 8.0)));
}

int SeriesPlot::seriesCount() const {
  return int(chart()->series().size());
}

}  // namespace widgets
}  // namespace umf
