#include "report/accuracy_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "common/versions.h"
#include "report/svg_figures.h"

namespace umf::report {
namespace {

using nlohmann::json;

std::string number(double value, const char* format) {
  if (!std::isfinite(value)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string cm(double metres) {
  return number(100.0 * metres, "%.1f");
}

double numberAt(const json& j, const char* key, double fallback = NAN) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string textAt(const json& j, const char* key, const std::string& fallback = "") {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

const json& arrayAt(const json& j, const char* key) {
  static const json empty = json::array();
  const auto it = j.find(key);
  return it != j.end() && it->is_array() ? *it : empty;
}

// One table row; `header` cells are <th>.
std::string row(const std::vector<std::string>& cells, bool header = false) {
  std::string out = "<tr>";
  for (const auto& c : cells) out += (header ? "<th>" : "<td>") + c + (header ? "</th>" : "</td>");
  return out + "</tr>\n";
}

std::string table(const std::vector<std::string>& head, const std::string& rows) {
  return "<table border=\"1\" cellspacing=\"0\" cellpadding=\"3\" width=\"100%\">\n" +
         row(head, true) + rows + "</table>\n";
}

std::string warningsSection(const json& r) {
  std::string out = "<h2>Warnings</h2>\n";
  const auto& flags = arrayAt(r, "flags");
  const bool checkpoints = r.contains("checkpoints");
  if (flags.empty() && checkpoints) return out + "<p>None: every self-check passed.</p>\n";
  out += "<ul>\n";
  if (!checkpoints)
    out +=
        "<li><b>no checkpoints</b>: the map was not tested against ground control; the "
        "figures below are the pipeline's own self-checks only.</li>\n";
  for (const auto& f : flags)
    out += "<li><b>" + xmlEscaped(textAt(f, "code")) + "</b>: " + xmlEscaped(textAt(f, "message")) +
           "</li>\n";
  return out + "</ul>\n";
}

// "meets" / "does not meet" a class, or "–" when none was chosen.
std::string verdict(double rmse, size_t count, double class_m) {
  if (class_m <= 0.0 || count == 0) return "–";
  return rmse <= class_m ? "meets " + cm(class_m) + " cm"
                         : "<b>does not meet</b> " + cm(class_m) + " cm";
}

std::string checkpointSection(const json& r, const ReportOptions& o) {
  std::string out = "<h2>Accuracy against checkpoints</h2>\n";
  const auto it = r.find("checkpoints");
  if (it == r.end() || !it->is_object())
    return out + "<p>No checkpoints were given (<code>run --checkpoints FILE</code>).</p>\n";
  const json& c = *it;
  const size_t nv = size_t(numberAt(c, "count_v", 0)), nh = size_t(numberAt(c, "count_h", 0));
  out +=
      "<p>Following the ASPRS Positional Accuracy Standards for Digital Geospatial Data, "
      "Edition 2 (2023): accuracy is stated as RMSE; the checkpoints' own survey accuracy is "
      "included, RMSE = &radic;(RMSE<sub>data</sub>&sup2; + RMSE<sub>checkpoints</sub>&sup2;). "
      "Checkpoint file: " +
      xmlEscaped(textAt(c, "file", "–")) + ".</p>\n";
  if (nv < 30)
    out += "<p><b>Only " + std::to_string(nv) +
           " checkpoints have a map surface: Edition 2 requires at least 30 for an accuracy "
           "statement.</b></p>\n";
  const double v = numberAt(c, "rmse_v_m"), h = numberAt(c, "rmse_h_m");
  std::string rows =
      row({"vertical (RMSE<sub>V</sub>)", std::to_string(nv), cm(numberAt(c, "mean_dz_m")),
           cm(numberAt(c, "rmse_v_data_m")), cm(numberAt(c, "rmse_v_checkpoints_m")), cm(v),
           verdict(v, nv, o.class_rmse_v_m)});
  if (nh > 0) {
    const auto& mean = arrayAt(c, "mean_dxy_m");
    const double mean_h = mean.size() == 2 && mean[0].is_number() && mean[1].is_number()
                              ? std::hypot(mean[0].get<double>(), mean[1].get<double>())
                              : NAN;
    rows += row({"horizontal (RMSE<sub>H</sub>)", std::to_string(nh), cm(mean_h),
                 cm(numberAt(c, "rmse_h_data_m")), cm(numberAt(c, "rmse_h_checkpoints_m")), cm(h),
                 verdict(h, nh, o.class_rmse_h_m)});
    rows += row({"3-D (RMSE<sub>3D</sub>)", std::to_string(std::min(nv, nh)), "–", "–", "–",
                 cm(numberAt(c, "rmse_3d_m")), "–"});
  } else {
    rows += row({"horizontal (RMSE<sub>H</sub>)", "0", "–", "–", "–", "not assessed", "–"});
  }
  out += table({"component", "count", "mean error (cm)", "RMSE data (cm)", "RMSE checkpoints (cm)",
                "RMSE (cm)", "accuracy class"},
               rows);
  std::string points;
  for (const auto& p : arrayAt(c, "checkpoints")) {
    const bool covered = p.value("covered", false);
    const auto& dxy = arrayAt(p, "dxy_m");
    const bool horizontal = dxy.size() == 2 && dxy[0].is_number() && dxy[1].is_number();
    points +=
        row({xmlEscaped(textAt(p, "id")), xmlEscaped(textAt(p, "kind")),
             covered ? cm(numberAt(p, "dz_m")) : "not covered",
             horizontal ? cm(dxy[0].get<double>()) : "–",
             horizontal ? cm(dxy[1].get<double>()) : "–", number(numberAt(p, "points"), "%.0f")});
  }
  out += "<h3>Checkpoint residuals (map − checkpoint)</h3>\n";
  out += table({"id", "kind", "dz (cm)", "dE (cm)", "dN (cm)", "map points"}, points);
  return out;
}

constexpr const char* kNoFigures =
    "<p><i>No figures.json beside report.json: the RTK and overlap figures are left out.</i></p>\n";

std::string figure(const std::string& svg, const std::string& caption) {
  return "<div class=\"figure\">\n" + svg + "<p class=\"caption\">" + caption + "</p>\n</div>\n";
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, size_t(q * double(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + long(k), values.end());
  return values[k];
}

// One session's MOGP-RTK figure: the predicted 1σ per axis at the scan times, the map's
// distance from the RTK mean (dots, by fix type), RTK dropouts shaded.
std::string rtkFigure(const json& series) {
  Chart chart;
  const std::string name = textAt(series, "session");
  chart.title = name + ": MOGP-RTK uncertainty and the map's distance from the RTK mean";
  chart.x_label = "time since the first scan (s)";
  chart.y_label = "cm";
  ChartSeries e{"σ East", "#1f77b4", {}, false, 1.5}, n{"σ North", "#2ca02c", {}, false, 1.5},
      u{"σ Up", "#ff7f0e", {}, false, 1.5}, fixed{"|map − RTK|, fixed", "#333333", {}, true, 1.6},
      other{"|map − RTK|, float / single", "#c0398f", {}, true, 1.8};
  std::vector<double> sigmas, residuals;
  double gap_start = NAN, last_t = NAN;
  for (const auto& sample : arrayAt(series, "samples")) {
    if (!sample.is_array() || sample.size() < 7) continue;
    bool numeric = true;
    for (const auto& v : sample) numeric &= v.is_number();
    if (!numeric) continue;
    const double t = sample[0].get<double>();
    e.points.push_back({t, 100.0 * sample[1].get<double>()});
    n.points.push_back({t, 100.0 * sample[2].get<double>()});
    u.points.push_back({t, 100.0 * sample[3].get<double>()});
    const double residual = 100.0 * sample[4].get<double>();
    (sample[5].get<int>() == 4 ? fixed : other).points.push_back({t, residual});
    const bool gap = sample[6].get<int>() != 0;
    if (!gap) {  // the scale follows the covered flight; a dropout's growth runs off the top
      for (int axis = 1; axis <= 3; ++axis)
        sigmas.push_back(100.0 * sample[size_t(axis)].get<double>());
      residuals.push_back(residual);
    }
    if (gap && std::isnan(gap_start)) gap_start = t;
    if (!gap && !std::isnan(gap_start)) chart.spans.push_back({gap_start, t}), gap_start = NAN;
    last_t = t;
  }
  if (!std::isnan(gap_start)) chart.spans.push_back({gap_start, last_t});
  if (e.points.empty()) return {};
  chart.series = {e, n, u, fixed, other};
  std::erase_if(chart.series, [](const ChartSeries& s) { return s.points.empty(); });
  chart.span_name = "RTK dropout";
  // Outliers are clipped, so that the σ lines keep a readable scale.
  chart.y_max = 1.2 * std::max({quantile(sigmas, 0.97), quantile(residuals, 0.97), 0.5});
  return figure(svgChart(chart),
                "Figure: " + xmlEscaped(name) +
                    ". Lines: the local multi-output GP's 1&sigma; per axis at each scan time "
                    "(measurement and clock-offset variance included); dots: the final map's "
                    "distance from the GP mean; grey: RTK dropouts, where the σ grows beyond the "
                    "axis (clipped).");
}

// Sessions as nodes (coloured by scene, the root ringed), inter-session loops as edges.
std::string sceneGraphFigure(const json& r) {
  std::vector<GraphNode> nodes;
  std::map<int, int> root_of_scene;
  for (const auto& scene : arrayAt(r, "scenes"))
    root_of_scene[int(numberAt(scene, "id", -1))] = int(numberAt(scene, "root", -1));
  for (const auto& s : arrayAt(r, "sessions")) {
    GraphNode node;
    node.id = int(numberAt(s, "id", -1));
    node.label = textAt(s, "name");
    node.group = int(numberAt(s, "scene", 0));
    node.root = root_of_scene.count(node.group) && root_of_scene[node.group] == node.id;
    nodes.push_back(node);
  }
  std::map<std::pair<int, int>, GraphEdge> edges;
  for (const auto& l : arrayAt(r, "loops")) {
    const int a = int(numberAt(l, "session_a", -1)), b = int(numberAt(l, "session_b", -1));
    if (a == b || a < 0 || b < 0) continue;
    GraphEdge& edge = edges[{std::min(a, b), std::max(a, b)}];
    edge.a = std::min(a, b), edge.b = std::max(a, b);
    (l.value("accepted", false) ? edge.accepted : edge.rejected) += 1;
  }
  std::vector<GraphEdge> list;
  for (const auto& [key, edge] : edges) list.push_back(edge);
  if (nodes.empty()) return {};
  return figure(svgSessionGraph(nodes, list),
                "Figure: the scene graph. Sessions (colour: scene, ringed: its root, whose frame "
                "the others are brought into) and their inter-session loops, accepted &#10003; / "
                "rejected &#10007; (dashed: none accepted).");
}

// One overlapping pair's DSM difference, its colour scale set by the pair's own spread.
std::string overlapFigure(const json& raster) {
  RasterFigure f;
  f.width = int(numberAt(raster, "width", 0)), f.height = int(numberAt(raster, "height", 0));
  f.cell_m = numberAt(raster, "cell_m", 1.0);
  const auto& dz = arrayAt(raster, "dz_mm");
  if (f.width <= 0 || f.height <= 0 || dz.size() != size_t(f.width) * size_t(f.height)) return {};
  std::vector<double> magnitudes;
  for (const auto& v : dz) {
    f.values.push_back(v.is_number() ? float(v.get<double>() / 1000.0) : NAN);
    if (v.is_number()) magnitudes.push_back(std::abs(v.get<double>() / 1000.0));
  }
  if (magnitudes.empty()) return {};
  const double spread = 2.0 * quantile(magnitudes, 0.95);
  f.range = std::clamp(niceStep(spread, 1), 0.02, 0.5);
  const std::string a = textAt(raster, "session_a"), b = textAt(raster, "session_b");
  f.title = a + " − " + b;
  return figure(svgRaster(f), "Figure: height difference " + xmlEscaped(a) + " − " + xmlEscaped(b) +
                                  " where both cover the ground (blue: " + xmlEscaped(a) +
                                  " lower, red: higher; dark: one session only).");
}

// "1 200: 96 / 3 / 1": the RTK epochs logged and their shares by solution type.
std::string fixSharesText(const json& session) {
  const auto it = session.find("rtk_fixes");
  if (it == session.end() || !it->is_object() || numberAt(*it, "epochs", 0) <= 0) return "none";
  return number(numberAt(*it, "epochs"), "%.0f") + ": " +
         number(100 * numberAt(*it, "fixed_share"), "%.0f") + " / " +
         number(100 * numberAt(*it, "float_share"), "%.0f") + " / " +
         number(100 * numberAt(*it, "single_share"), "%.0f");
}

// The map's own sharpness, without any reference: the mean thickness of the fine stage's
// planes after the coarse solve and after every fine iteration, per scene.
std::string sharpnessSection(const json& r) {
  std::string rows;
  for (const auto& scene : arrayAt(r, "scenes")) {
    const std::string id = number(numberAt(scene, "id"), "%.0f");
    int step = 0;
    for (const auto& f : arrayAt(scene, "fine"))
      rows += row({id, "fine " + std::to_string(++step), number(numberAt(f, "planes"), "%.0f"),
                   number(numberAt(f, "plane_points"), "%.0f"),
                   number(1000.0 * numberAt(f, "mean_thickness_m"), "%.1f"),
                   number(numberAt(f, "cost_after"), "%.1f")});
  }
  const std::string head = "<h2>Map sharpness</h2>\n";
  if (rows.empty())
    return head + "<p>The fine stage did not run: no plane-thickness figures.</p>\n";
  return head +
         "<p>Without a reference map, the map's local sharpness is the thickness of its planar "
         "surfaces: the spread of the points normal to each local plane of the voxel plane "
         "map (&radic;&lambda;<sub>3</sub>, weighted by points), all sessions together; it "
         "falls as the fine stage aligns the scans.</p>\n" +
         table({"scene", "step", "planes", "plane points", "mean thickness (mm)", "cost"}, rows);
}

std::string sessionsSection(const json& r, const json* figures) {
  std::string rows;
  for (const auto& s : arrayAt(r, "sessions"))
    rows += row({xmlEscaped(textAt(s, "name")), number(numberAt(s, "id"), "%.0f"),
                 number(numberAt(s, "scans"), "%.0f"), fixSharesText(s),
                 xmlEscaped(textAt(s, "rtk_status", "none")),
                 number(numberAt(s, "time_offset_final_s", numberAt(s, "time_offset_s")), "%.4f"),
                 number(1e3 * numberAt(s, "time_offset_sigma_s"), "%.1f"),
                 number(1e3 * numberAt(s, "time_offset_graph_correction_s"), "%+.1f"),
                 cm(numberAt(s, "rtk_to_scene_rmse_m"))});
  std::string out = "<h2>Sessions and RTK</h2>\n" +
                    table({"session", "id", "scans", "RTK epochs: fixed / float / single (%)",
                           "RTK status", "clock offset (s)", "offset σ (ms)",
                           "coarse-graph correction (ms)", "RTK-to-scene RMSE (cm)"},
                          rows);
  if (!figures) return out + kNoFigures;
  for (const auto& series : arrayAt(*figures, "rtk")) out += rtkFigure(series);
  return out;
}

std::string sceneGraphSection(const json& r) {
  std::string out = "<h2>Scene graph</h2>\n";
  size_t accepted = 0, rejected = 0, manual = 0, user_accepted = 0, user_rejected = 0;
  std::map<std::string, size_t> reasons;
  for (const auto& l : arrayAt(r, "loops")) {
    const bool ok = l.value("accepted", false);
    (ok ? accepted : rejected) += 1;
    manual += l.value("manual", false) ? 1 : 0;
    user_accepted += l.value("user_accepted", false) ? 1 : 0;
    user_rejected += textAt(l, "reason") == "rejected by the user" ? 1 : 0;
    if (!ok) {
      std::string reason = textAt(l, "reason", "rejected");
      reason = reason.substr(0, reason.find(':'));  // the check, without its figures
      ++reasons[reason];
    }
  }
  out += "<p>" + std::to_string(accepted) + " loops accepted, " + std::to_string(rejected) +
         " rejected. The user's decisions: " + std::to_string(manual) + " loops added, " +
         std::to_string(user_accepted) + " accepted (RANSAC cannot overrule them), " +
         std::to_string(user_rejected) + " rejected.</p>\n";
  std::string reason_rows;
  for (const auto& [reason, count] : reasons)
    reason_rows += row({xmlEscaped(reason), std::to_string(count)});
  if (!reasons.empty()) out += table({"rejected by", "loops"}, reason_rows);
  std::string scene_rows;
  for (const auto& s : arrayAt(r, "scenes")) {
    std::string members;
    for (const auto& m : arrayAt(s, "sessions"))
      if (m.is_number()) members += (members.empty() ? "" : ", ") + std::to_string(m.get<int>());
    scene_rows += row({number(numberAt(s, "id"), "%.0f"), number(numberAt(s, "root"), "%.0f"),
                       members, xmlEscaped(textAt(s, "frame"))});
  }
  return out + table({"scene", "root session id", "session ids", "frame"}, scene_rows) +
         sceneGraphFigure(r);
}

// The rasters of the pairs that agree least (by 95 % of |dz| in the overlap table), at most
// kMaxRasters: a survey of many flights has hundreds of overlapping pairs.
constexpr size_t kMaxRasters = 12;

std::string overlapFigures(const json& r, const json& figures) {
  std::map<std::pair<std::string, std::string>, double> dz_p95;
  for (const auto& p : arrayAt(r, "overlap_qa"))
    dz_p95[{textAt(p, "session_a"), textAt(p, "session_b")}] = numberAt(p, "dz_abs_p95_m", 0.0);
  std::vector<std::pair<double, const json*>> ranked;
  for (const auto& raster : arrayAt(figures, "overlap_rasters")) {
    const auto it = dz_p95.find({textAt(raster, "session_a"), textAt(raster, "session_b")});
    ranked.push_back({it == dz_p95.end() ? 0.0 : it->second, &raster});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::string out;
  for (size_t i = 0; i < ranked.size() && i < kMaxRasters; ++i)
    out += overlapFigure(*ranked[i].second);
  if (ranked.size() > kMaxRasters)
    out += "<p><i>The " + std::to_string(kMaxRasters) + " pairs that agree least are drawn; the " +
           std::to_string(ranked.size() - kMaxRasters) +
           " others' rasters are in figures.json and the GUI's Overlap QA.</i></p>\n";
  return out;
}

std::string overlapSection(const json& r, const json* figures) {
  std::string rows;
  for (const auto& p : arrayAt(r, "overlap_qa"))
    rows += row({xmlEscaped(textAt(p, "session_a")) + " / " + xmlEscaped(textAt(p, "session_b")),
                 number(numberAt(p, "area_m2"), "%.0f"), cm(numberAt(p, "dz_mean_m")),
                 cm(numberAt(p, "dz_abs_p95_m")), cm(numberAt(p, "separation_mean_m")),
                 cm(numberAt(p, "separation_p95_m"))});
  if (rows.empty()) return "<h2>Strip overlap</h2>\n<p>No overlapping session pairs.</p>\n";
  std::string out =
      "<h2>Strip overlap</h2>\n" + table({"pair", "area (m²)", "mean dz (cm)", "|dz| 95 % (cm)",
                                          "plane separation (cm)", "separation 95 % (cm)"},
                                         rows);
  if (!figures) return out + kNoFigures;
  return out + overlapFigures(r, *figures);
}

std::string processingSection(const json& r) {
  std::string out = "<h2>Processing</h2>\n";
  std::string rows;
  for (const auto& t : arrayAt(r, "stage_timings")) {
    const std::string name = textAt(t, "name");
    if (name.find('/') != std::string::npos) continue;  // sub-stages are in report.json
    rows += row({xmlEscaped(name), number(numberAt(t, "wall_s"), "%.1f"),
                 number(numberAt(t, "cpu_s"), "%.1f")});
  }
  out += table({"stage", "wall (s)", "CPU (s)"}, rows);
  std::string changed;
  for (const auto& p : arrayAt(r, "parameters_changed"))
    changed += row({xmlEscaped(textAt(p, "group")) + "." + xmlEscaped(textAt(p, "name")),
                    number(numberAt(p, "value"), "%g"), number(numberAt(p, "default"), "%g")});
  out += changed.empty() ? "<p>Every parameter at its default.</p>\n"
                         : table({"parameter", "value", "default"}, changed);
  std::string libraries = "UAV-MapFusion " + projectVersion();
  for (const auto& [name, version] : coreLibraryVersions())
    libraries += ", " + name + " " + version;
  return out + "<p>Software: " + xmlEscaped(libraries) + ".</p>\n";
}

}  // namespace

Expected<std::string> accuracyReportHtml(const std::string& report_json,
                                         const ReportOptions& options,
                                         const std::string& figures_json) {
  json r;
  try {
    r = json::parse(report_json);
  } catch (const json::exception& e) {
    return fail(ErrorCode::BadHeader, std::string("report.json is not JSON: ") + e.what());
  }
  if (!r.is_object() || !r.contains("sessions"))
    return fail(ErrorCode::BadValue, "report.json has no sessions: not a run's report");
  json figures;
  if (!figures_json.empty()) {
    try {
      figures = json::parse(figures_json);
    } catch (const json::exception& e) {
      return fail(ErrorCode::BadHeader, std::string("figures.json is not JSON: ") + e.what());
    }
    if (!figures.is_object())
      return fail(ErrorCode::BadValue, "figures.json is not an object of figure data");
  }
  const json* figure_data = figures.is_object() ? &figures : nullptr;
  try {
    const auto& origin = arrayAt(r, "enu_origin");
    std::string where = "–";
    if (origin.size() == 3 && origin[0].is_number() && origin[1].is_number() &&
        origin[2].is_number())
      where = number(origin[0].get<double>(), "%.8f") + "°, " +
              number(origin[1].get<double>(), "%.8f") + "°, " +
              number(origin[2].get<double>(), "%.3f") + " m";
    std::string html =
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + xmlEscaped(options.title) +
        "</title>\n<style>body{font-family:sans-serif;font-size:10pt} table{border-collapse:"
        "collapse;margin-bottom:8pt} th{background:#e8e8e8} td,th{padding:2pt 5pt} "
        ".caption{font-size:9pt;color:#444} .figure{margin:6pt 0 10pt 0}</style>"
        "</head><body>\n<h1>" +
        xmlEscaped(options.title) + "</h1>\n<p>Project: " + xmlEscaped(options.project) +
        "<br>Generated: " + xmlEscaped(options.generated) +
        "<br>Coordinate reference system: " + xmlEscaped(textAt(r, "crs", "–")) +
        "<br>Project ENU origin (WGS 84): " + where +
        "<br>Stage reached: " + xmlEscaped(textAt(r, "stage_reached", "–")) + "</p>\n";
    html += warningsSection(r) + checkpointSection(r, options) + sessionsSection(r, figure_data) +
            sceneGraphSection(r) + overlapSection(r, figure_data) + sharpnessSection(r) +
            processingSection(r);
    return html + "</body></html>\n";
  } catch (const json::exception& e) {
    return fail(ErrorCode::BadValue, std::string("report.json: ") + e.what());
  }
}

}  // namespace umf::report
