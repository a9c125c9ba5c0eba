#include "report/svg_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace umf::report {
namespace {

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", v);
  return text;
}

// A tick label with as many decimals as the step needs.
std::string tickLabel(double value, double step) {
  const int decimals = std::clamp(int(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, std::abs(value) < step * 1e-6 ? 0.0 : value);
  return text;
}

std::string text(double x, double y, const std::string& content, const char* anchor = "start",
                 int size = 11, const char* extra = "") {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" font-family=\"sans-serif\" font-size=\"" +
         std::to_string(size) + "\" text-anchor=\"" + anchor + "\" fill=\"#222222\"" + extra + ">" +
         xmlEscaped(content) + "</text>\n";
}

std::string open(int width, int height) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.2\" baseProfile=\"tiny\" "
         "width=\"" +
         std::to_string(width) + "\" height=\"" + std::to_string(height) + "\" viewBox=\"0 0 " +
         std::to_string(width) + " " + std::to_string(height) +
         "\">\n<rect x=\"0\" y=\"0\" width=\"" + std::to_string(width) + "\" height=\"" +
         std::to_string(height) + "\" fill=\"#ffffff\"/>\n";
}

// Blue (below) – white – red (above), as the GUI's overlap raster.
std::string divergingColour(double t) {
  t = std::clamp(t, -1.0, 1.0);
  const int fade = int(std::lround(255.0 * (1.0 - std::abs(t))));
  char colour[8];
  if (t < 0)
    std::snprintf(colour, sizeof colour, "#%02x%02xff", fade, fade);
  else
    std::snprintf(colour, sizeof colour, "#ff%02x%02x", fade, fade);
  return colour;
}

const char* kSceneColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                               "#9467bd", "#8c564b", "#e377c2", "#17becf"};

}  // namespace

std::string xmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

double niceStep(double range, int ticks) {
  if (!(range > 0.0) || !std::isfinite(range)) return 1.0;
  const double raw = range / std::max(1, ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * magnitude * 1.0000001) return m * magnitude;
  return 10.0 * magnitude;
}

std::string svgChart(const Chart& c) {
  const double left = 58, right = 12, top = 26, bottom = 40;
  const double plot_w = c.width - left - right, plot_h = c.height - top - bottom;
  double x_min = INFINITY, x_max = -INFINITY, y_max = 0.0;
  for (const auto& s : c.series)
    for (const auto& [x, y] : s.points) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x_min = std::min(x_min, x), x_max = std::max(x_max, x), y_max = std::max(y_max, y);
    }
  if (!std::isfinite(x_min)) x_min = 0.0, x_max = 1.0;
  if (x_max <= x_min) x_max = x_min + 1.0;
  if (c.y_max > 0.0) y_max = c.y_max;
  if (y_max <= 0.0) y_max = 1.0;
  const double y_step = niceStep(y_max, 5);
  y_max = std::ceil(y_max / y_step - 1e-9) * y_step;
  const double x_step = niceStep(x_max - x_min, 8);
  auto px = [&](double x) { return left + (x - x_min) / (x_max - x_min) * plot_w; };
  auto py = [&](double y) { return top + plot_h - std::clamp(y / y_max, 0.0, 1.0) * plot_h; };

  std::string svg = open(c.width, c.height);
  svg += text(c.width / 2.0, 16, c.title, "middle", 12, " font-weight=\"bold\"");
  for (const auto& [a, b] : c.spans)
    svg += "<rect x=\"" + num(px(std::max(a, x_min))) + "\" y=\"" + num(top) + "\" width=\"" +
           num(std::max(1.0, px(std::min(b, x_max)) - px(std::max(a, x_min)))) + "\" height=\"" +
           num(plot_h) + "\" fill=\"#d8d8d8\"/>\n";
  for (double y = 0.0; y <= y_max + 1e-9; y += y_step) {
    svg += "<line x1=\"" + num(left) + "\" y1=\"" + num(py(y)) + "\" x2=\"" + num(left + plot_w) +
           "\" y2=\"" + num(py(y)) + "\" stroke=\"#e4e4e4\" stroke-width=\"1\"/>\n";
    svg += text(left - 5, py(y) + 4, tickLabel(y, y_step), "end", 10);
  }
  for (double x = std::ceil(x_min / x_step) * x_step; x <= x_max + 1e-9; x += x_step)
    svg += text(px(x), top + plot_h + 14, tickLabel(x, x_step), "middle", 10);
  svg += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(plot_w) +
         "\" height=\"" + num(plot_h) +
         "\" fill=\"none\" stroke=\"#555555\" stroke-width=\"1\"/>\n";
  svg += text(left + plot_w / 2, c.height - 6, c.x_label, "middle", 11);
  svg += "<g transform=\"translate(13," + num(top + plot_h / 2) + ") rotate(-90)\">" +
         text(0, 0, c.y_label, "middle", 11) + "</g>\n";
  for (const auto& s : c.series) {
    if (s.dots) {
      for (const auto& [x, y] : s.points)
        if (std::isfinite(x) && std::isfinite(y) && y <= y_max)
          svg += "<circle cx=\"" + num(px(x)) + "\" cy=\"" + num(py(y)) + "\" r=\"" + num(s.width) +
                 "\" fill=\"" + s.colour + "\"/>\n";
      continue;
    }
    std::string points;
    for (const auto& [x, y] : s.points)
      if (std::isfinite(x) && std::isfinite(y)) points += num(px(x)) + "," + num(py(y)) + " ";
    if (!points.empty())
      svg += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + s.colour +
             "\" stroke-width=\"" + num(s.width) + "\"/>\n";
  }
  // The legend along the top of the plot, wrapped into a second row when it is long.
  double lx = left + 8, ly = top + 12;
  auto legend = [&](const std::string& name, const std::string& colour, bool dot) {
    const double item_w = 24 + 6.2 * double(name.size());
    if (lx + item_w > left + plot_w && lx > left + 8) lx = left + 8, ly += 14;
    svg += dot ? "<circle cx=\"" + num(lx + 5) + "\" cy=\"" + num(ly - 4) + "\" r=\"3\" fill=\"" +
                     colour + "\"/>\n"
               : "<rect x=\"" + num(lx) + "\" y=\"" + num(ly - 6) +
                     "\" width=\"12\" height=\"4\" " + "fill=\"" + colour + "\"/>\n";
    svg += text(lx + 16, ly, name, "start", 10);
    lx += item_w;
  };
  for (const auto& s : c.series) legend(s.name, s.colour, s.dots);
  if (!c.spans.empty() && !c.span_name.empty()) legend(c.span_name, "#c8c8c8", false);
  return svg + "</svg>\n";
}

std::string svgRaster(const RasterFigure& r) {
  if (r.width <= 0 || r.height <= 0 || r.values.size() != size_t(r.width) * size_t(r.height))
    return {};
  const double cell_px = double(r.max_px) / double(std::max(r.width, r.height));
  const double map_w = cell_px * r.width, map_h = cell_px * r.height;
  const double top = 24, left = 8, bar_x = left + map_w + 18;
  const int width = int(std::ceil(bar_x + 70)), height = int(std::ceil(top + map_h + 34));
  std::string svg = open(width, height);
  svg += text(left, 15, r.title, "start", 12, " font-weight=\"bold\"");
  svg += "<rect x=\"" + num(left) + "\" y=\"" + num(top) + "\" width=\"" + num(map_w) +
         "\" height=\"" + num(map_h) + "\" fill=\"#3c3c3c\"/>\n";
  // 41 colour levels; a run of equal levels along a row is one rectangle.
  auto level = [&](float v) {
    return std::isfinite(v) ? int(std::lround(std::clamp(v / r.range, -1.0, 1.0) * 20.0)) : 99;
  };
  for (int row = 0; row < r.height; ++row) {
    const double y = top + map_h - (row + 1) * cell_px;  // north up
    for (int col = 0; col < r.width;) {
      const int l = level(r.values[size_t(row) * size_t(r.width) + size_t(col)]);
      int end = col + 1;
      while (end < r.width && level(r.values[size_t(row) * size_t(r.width) + size_t(end)]) == l)
        ++end;
      if (l != 99)
        svg += "<rect x=\"" + num(left + col * cell_px) + "\" y=\"" + num(y) + "\" width=\"" +
               num((end - col) * cell_px + 0.4) + "\" height=\"" + num(cell_px + 0.4) +
               "\" fill=\"" + divergingColour(l / 20.0) + "\"/>\n";
      col = end;
    }
  }
  // The colour bar: +range at the top, −range at the bottom.
  const int steps = 20;
  for (int i = 0; i < steps; ++i) {
    const double t = 1.0 - 2.0 * (i + 0.5) / steps;
    svg += "<rect x=\"" + num(bar_x) + "\" y=\"" + num(top + i * map_h / steps) +
           "\" width=\"14\" height=\"" + num(map_h / steps + 0.4) + "\" fill=\"" +
           divergingColour(t) + "\"/>\n";
  }
  char range_text[32];
  std::snprintf(range_text, sizeof range_text, "%+.3g %s", r.range, r.unit.c_str());
  svg += text(bar_x + 18, top + 9, range_text, "start", 10);
  svg += text(bar_x + 18, top + map_h / 2 + 4, "0", "start", 10);
  std::snprintf(range_text, sizeof range_text, "%+.3g %s", -r.range, r.unit.c_str());
  svg += text(bar_x + 18, top + map_h, range_text, "start", 10);
  // A scale bar of a round length, about a third of the raster's width.
  const double ground_w = r.width * r.cell_m;
  const double bar_m = niceStep(ground_w / 3.0, 1);
  const double bar_px = bar_m / r.cell_m * cell_px;
  const double sy = top + map_h + 14;
  svg += "<rect x=\"" + num(left) + "\" y=\"" + num(sy - 4) + "\" width=\"" + num(bar_px) +
         "\" height=\"4\" fill=\"#222222\"/>\n";
  svg += text(left + bar_px + 6, sy,
              tickLabel(bar_m, bar_m) + " m  (cell " + tickLabel(r.cell_m, r.cell_m / 10.0) +
                  " m, north up)",
              "start", 10);
  return svg + "</svg>\n";
}

std::string svgSessionGraph(const std::vector<GraphNode>& nodes,
                            const std::vector<GraphEdge>& edges, int size_px) {
  const double centre = size_px / 2.0, radius = size_px / 2.0 - 58.0;
  std::map<int, std::pair<double, double>> at;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const double angle =
        -M_PI / 2 + 2.0 * M_PI * double(i) / double(std::max<size_t>(1, nodes.size()));
    at[nodes[i].id] = {centre + radius * std::cos(angle), centre + radius * std::sin(angle)};
  }
  std::string svg = open(size_px, size_px);
  std::vector<std::pair<double, double>> labels;
  std::string edge_labels;  // drawn over every edge
  for (const auto& e : edges) {
    if (!at.count(e.a) || !at.count(e.b) || e.a == e.b) continue;
    const auto [ax, ay] = at[e.a];
    const auto [bx, by] = at[e.b];
    const double width = e.accepted > 0 ? 1.5 + 1.5 * std::log2(1.0 + e.accepted) : 1.5;
    svg += "<line x1=\"" + num(ax) + "\" y1=\"" + num(ay) + "\" x2=\"" + num(bx) + "\" y2=\"" +
           num(by) + "\" stroke=\"" + (e.accepted > 0 ? "#4a4a4a" : "#b0b0b0") +
           "\" stroke-width=\"" + num(width) + "\"" +
           (e.accepted > 0 ? "" : " stroke-dasharray=\"5,4\"") + "/>\n";
    // The label at the edge's middle, or moved along it where another label is already.
    double lx = (ax + bx) / 2, ly = (ay + by) / 2;
    for (double t : {0.5, 0.3, 0.7, 0.2, 0.8}) {
      lx = ax + t * (bx - ax), ly = ay + t * (by - ay);
      const bool free = std::none_of(labels.begin(), labels.end(), [&](const auto& p) {
        return std::abs(p.first - lx) < 58 && std::abs(p.second - ly) < 16;
      });
      if (free) break;
    }
    labels.push_back({lx, ly});
    edge_labels += "<rect x=\"" + num(lx - 27) + "\" y=\"" + num(ly - 10) +
                   "\" width=\"54\" height=\"14\" fill=\"#ffffff\" fill-opacity=\"0.85\"/>\n";
    edge_labels +=
        text(lx, ly + 1,
             std::to_string(e.accepted) + " \u2713 / " + std::to_string(e.rejected) + " \u2717",
             "middle", 10);
  }
  svg += edge_labels;
  for (const auto& n : nodes) {
    const auto [x, y] = at[n.id];
    const char* colour = kSceneColours[size_t(std::max(0, n.group)) % std::size(kSceneColours)];
    svg += "<circle cx=\"" + num(x) + "\" cy=\"" + num(y) + "\" r=\"" + (n.root ? "15" : "12") +
           "\" fill=\"" + colour + "\" stroke=\"#222222\" stroke-width=\"" + (n.root ? "3" : "1") +
           "\"/>\n";
    const double label_y = y < centre ? y - 20 : y + 28;
    const std::string label = n.label + (n.root ? " (root)" : "");
    const double label_w = 6.6 * double(label.size()) + 6;
    svg += "<rect x=\"" + num(x - label_w / 2) + "\" y=\"" + num(label_y - 11) + "\" width=\"" +
           num(label_w) + "\" height=\"15\" fill=\"#ffffff\" fill-opacity=\"0.9\"/>\n";
    svg += text(x, label_y, label, "middle", 11);
  }
  return svg + "</svg>\n";
}

}  // namespace umf::report
