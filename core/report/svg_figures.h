#pragma once
// The accuracy report's figures as SVG text (a browser shows it inline; the PDF writer renders
// it to an image): a line / dot chart with axes, a height-difference raster with its colour
// scale, and the session graph. Plain data in, markup out; no drawing library.
#include <string>
#include <utility>
#include <vector>

namespace umf::report {

struct ChartSeries {
  std::string name, colour;                       ///< colour: "#rrggbb"
  std::vector<std::pair<double, double>> points;  ///< (x, y), in the chart's units
  bool dots = false;                              ///< dots instead of a line
  double width = 1.5;                             ///< line width or dot radius, px
};

struct Chart {
  std::string title, x_label, y_label;
  int width = 640, height = 230;
  std::vector<ChartSeries> series;
  std::vector<std::pair<double, double>> spans;  ///< x ranges shaded grey (e.g. RTK dropouts)
  std::string span_name;                         ///< their legend entry
  double y_max = 0.0;                            ///< > 0: the axis ends here (outliers clipped)
};

/// A chart with ticked axes (round steps), a legend, and its series clipped to the axes.
std::string svgChart(const Chart& chart);

struct RasterFigure {
  std::string title;
  int width = 0, height = 0;  ///< cells; row 0 is the southern edge
  double cell_m = 1.0;
  std::vector<float> values;  ///< row-major, NaN: no data
  double range = 0.1;         ///< the colour scale spans ±range (blue − white − red)
  std::string unit = "m";
  int max_px = 300;  ///< the longer side of the drawn raster
};

/// Cells as rectangles (equal neighbours merged), a colour bar and a scale bar in metres.
std::string svgRaster(const RasterFigure& raster);

struct GraphNode {
  int id = 0;
  std::string label;
  int group = 0;  ///< scene: nodes of a scene share a colour
  bool root = false;
};

struct GraphEdge {
  int a = 0, b = 0;  ///< node ids
  int accepted = 0, rejected = 0;
};

/// Sessions on a circle; an edge per session pair with loops, as wide as its accepted loops
/// (dashed grey when none was accepted), labelled "accepted ✓ / rejected ✗".
std::string svgSessionGraph(const std::vector<GraphNode>& nodes,
                            const std::vector<GraphEdge>& edges, int size_px = 360);

/// `text` with &, <, > and " as XML entities (for SVG and HTML alike).
std::string xmlEscaped(const std::string& text);

/// A round axis step for `range` with about `ticks` ticks (1, 2 or 5 × 10^k).
double niceStep(double range, int ticks);

}  // namespace umf::report
