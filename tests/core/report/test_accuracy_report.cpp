#include <QProcess>
#include <QStandardPaths>
#include <QtTest>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipeline/figures_json.h"
#include "report/accuracy_report.h"
#include "report/svg_figures.h"

using namespace umf;

namespace {
// A run's report.json with the keys the report reads (figures chosen to be recognisable).
nlohmann::json sampleReport(size_t checkpoints) {
  nlohmann::json points = nlohmann::json::array();
  for (size_t i = 0; i < checkpoints; ++i)
    points.push_back({{"id", "GCP" + std::to_string(i + 1)},
                      {"kind", "ground"},
                      {"covered", true},
                      {"dz_m", 0.0123},
                      {"points", 400}});
  return {
      {"crs", "EPSG:32650"},
      {"enu_origin", {22.5, 113.9, 30.0}},
      {"stage_reached", "fine"},
      {"sessions",
       {{{"name", "flight-01"},
         {"id", 1},
         {"scans", 600},
         {"rtk_status", "ok"},
         {"time_offset_s", 18.3409},
         {"time_offset_graph_correction_s", -0.0043},
         {"time_offset_final_s", 18.3366},
         {"time_offset_sigma_s", 0.0021},
         {"rtk_to_scene_rmse_m", 0.0467},
         {"rtk_fixes",
          {{"epochs", 1200},
           {"fixed_share", 0.96},
           {"float_share", 0.03},
           {"single_share", 0.01}}}}}},
      {"flags",
       {{{"code", "clock_offset_uncertain"}, {"message", "flight-01: clock offset uncertain"}}}},
      {"loops",
       {{{"accepted", true}},
        {{"accepted", false}, {"reason", "ICP: fitness 0.37"}},
        {{"accepted", true}, {"user_accepted", true}},
        {{"accepted", false}, {"reason", "rejected by the user"}}}},
      {"scenes",
       {{{"id", 0},
         {"root", 1},
         {"sessions", {1}},
         {"frame", "enu"},
         {"fine",
          {{{"planes", 227},
            {"plane_points", 119939},
            {"mean_thickness_m", 0.0361},
            {"cost_after", 1523.3}}}}}}},
      {"overlap_qa",
       {{{"session_a", "flight-01"},
         {"session_b", "flight-02"},
         {"area_m2", 1200.0},
         {"dz_mean_m", 0.004},
         {"dz_abs_p95_m", 0.031},
         {"separation_mean_m", 0.009},
         {"separation_p95_m", 0.021}}}},
      {"stage_timings", {{{"name", "scene_graph"}, {"wall_s", 12.5}, {"cpu_s", 20.0}}}},
      {"parameters_changed",
       {{{"group", "fine"}, {"name", "max_iterations"}, {"value", 3}, {"default", 5}}}},
      {"checkpoints",
       {{"file", "checkpoints.csv"},
        {"count_v", checkpoints},
        {"count_h", 4},
        {"mean_dz_m", 0.0123},
        {"rmse_v_data_m", 0.0234},
        {"rmse_v_checkpoints_m", 0.015},
        {"rmse_v_m", 0.0278},
        {"mean_dxy_m", {0.01, -0.02}},
        {"rmse_h_data_m", 0.0456},
        {"rmse_h_checkpoints_m", 0.0141},
        {"rmse_h_m", 0.0477},
        {"rmse_3d_m", 0.0552},
        {"checkpoints", points}}}};
}
// figures.json for sampleReport: one session's MOGP series with a dropout, one 4 × 3 raster.
nlohmann::json sampleFigures() {
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i < 50; ++i) {
    const bool gap = i >= 20 && i < 25;
    samples.push_back(
        {0.2 * i, gap ? 0.8 : 0.02, 0.03, 0.05, 0.01 + 0.001 * i, i % 10 ? 4 : 5, gap ? 1 : 0});
  }
  return {{"rtk", {{{"session", "flight-01"}, {"id", 1}, {"samples", samples}}}},
          {"overlap_rasters",
           {{{"session_a", "flight-01"},
             {"session_b", "flight-02"},
             {"x0_m", 0.0},
             {"y0_m", 0.0},
             {"cell_m", 2.0},
             {"width", 4},
             {"height", 3},
             {"dz_mm", {10, 10, 10, -40, nullptr, 0, 0, 0, 25, 25, -25, nullptr}}}}}};
}

int count(const QString& text, const char* what) {
  return int(text.count(QString::fromLatin1(what)));
}
}  // namespace

class TestAccuracyReport : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private Q_SLOTS:
  void theHtmlCarriesTheFiguresAndTheWarnings() {
    report::ReportOptions o;
    o.class_rmse_v_m = 0.05, o.class_rmse_h_m = 0.04;
    const auto html = report::accuracyReportHtml(sampleReport(35).dump(), o);
    QVERIFY(html);
    const QString text = QString::fromStdString(*html);
    for (const char* expected :
         {"2.8</td>", "4.8</td>", "5.5</td>", "2.3</td>", "1.2</td>", "meets 5.0 cm",
          "does not meet</b> 4.0 cm", "clock_offset_uncertain", "fine.max_iterations", "EPSG:32650",
          "18.3366</td>", "-4.3</td>", "2 loops accepted, 2 rejected",
          "0 loops added, 1 accepted (RANSAC cannot overrule them), 1 rejected", "1200: 96 / 3 / 1",
          "Map sharpness", "<td>36.1</td>"})
      QVERIFY2(text.contains(expected), expected);
    QVERIFY(!text.contains("at least 30"));
  }

  void fewCheckpointsAreSaidOnTheFirstPage() {
    const auto html = report::accuracyReportHtml(sampleReport(12).dump(), {});
    QVERIFY(html);
    QVERIFY(QString::fromStdString(*html).contains("Only 12 checkpoints"));
  }

  void withoutCheckpointsTheReportSaysSo() {
    auto r = sampleReport(0);
    r.erase("checkpoints");
    const auto html = report::accuracyReportHtml(r.dump(), {});
    QVERIFY(html);
    QVERIFY(QString::fromStdString(*html).contains("not tested against ground control"));
  }

  void theFiguresAreDrawnFromFiguresJson() {
    const auto html =
        report::accuracyReportHtml(sampleReport(35).dump(), {}, sampleFigures().dump());
    QVERIFY(html);
    const QString text = QString::fromStdString(*html);
    // The MOGP chart, the scene graph and the raster: three inline SVG figures with captions.
    QCOMPARE(count(text, "<svg "), 3);
    QCOMPARE(count(text, "</svg>"), 3);
    QCOMPARE(count(text, "class=\"caption\""), 3);
    QVERIFY(text.contains("flight-01: MOGP-RTK uncertainty"));
    QVERIFY(text.contains("flight-01 − flight-02"));
    QVERIFY(text.contains("RTK dropout"));
    QVERIFY(!text.contains("No figures.json"));
    // Without figures.json the scene graph is still drawn (from report.json alone).
    const auto bare = report::accuracyReportHtml(sampleReport(35).dump(), {});
    QVERIFY(bare);
    QCOMPARE(count(QString::fromStdString(*bare), "<svg "), 1);
    QVERIFY(QString::fromStdString(*bare).contains("No figures.json"));
    QVERIFY(!report::accuracyReportHtml(sampleReport(35).dump(), {}, "{broken"));
    QVERIFY(!report::accuracyReportHtml(sampleReport(35).dump(), {}, "[1, 2]"));
  }

  void manyPairsDrawOnlyTheWorstAgreeingRasters() {
    auto r = sampleReport(35);
    auto f = sampleFigures();
    const auto raster = f["overlap_rasters"][0];
    r["overlap_qa"] = nlohmann::json::array();
    f["overlap_rasters"] = nlohmann::json::array();
    for (int k = 0; k < 15; ++k) {
      const std::string b = "flight-" + std::to_string(10 + k);
      r["overlap_qa"].push_back({{"session_a", "flight-01"},
                                 {"session_b", b},
                                 {"area_m2", 1000.0},
                                 {"dz_abs_p95_m", 0.01 * k}});
      auto copy = raster;
      copy["session_b"] = b;
      f["overlap_rasters"].push_back(copy);
    }
    const auto html = report::accuracyReportHtml(r.dump(), {}, f.dump());
    QVERIFY(html);
    const QString text = QString::fromStdString(*html);
    QCOMPARE(count(text, "Figure: height difference"), 12);
    QVERIFY(text.contains("flight-01 − flight-24"));   // the worst (k = 14) is drawn
    QVERIFY(!text.contains("flight-01 − flight-10"));  // the best three are not
    QVERIFY(text.contains("the 3 others' rasters are in figures.json"));
  }

  void theRasterMergesEqualCellsAndScalesToItsRange() {
    report::RasterFigure f;
    f.width = 4, f.height = 1, f.cell_m = 1.0, f.range = 0.1;
    f.values = {0.05f, 0.05f, NAN, -0.2f};
    const QString svg = QString::fromStdString(report::svgRaster(f));
    // Background, the two equal cells as one rectangle, the clamped −0.2 as full blue, 20
    // colour-bar steps, the scale bar; NaN has none.
    QCOMPARE(count(svg, "<rect "), 1 + 1 + 1 + 1 + 20 + 1);
    QVERIFY(svg.contains("fill=\"#0000ff\""));
    QVERIFY(svg.contains("+0.1 m"));
    QVERIFY(report::svgRaster({}).empty());
  }

  void chartAxesUseRoundSteps() {
    QCOMPARE(report::niceStep(10.0, 5), 2.0);
    QCOMPARE(report::niceStep(0.37, 5), 0.1);
    QCOMPARE(report::niceStep(73.0, 8), 10.0);
    report::Chart chart;
    chart.y_max = 5.0;
    chart.series = {{"dots", "#000000", {{0.0, 1.0}, {1.0, 4.0}, {2.0, 9.0}}, true, 2.0}};
    const QString svg = QString::fromStdString(report::svgChart(chart));
    QCOMPARE(count(svg, "<circle "), 2 + 1);  // 9 is above the axis: left out; + legend dot
  }

  void rastersAreThinnedByBlockMeans() {
    eval::DifferenceRaster r;
    r.width = 3, r.height = 2, r.cell_m = 0.5;
    r.dz = {1.0f, 3.0f, 5.0f, NAN, 2.0f, NAN};
    const auto t = pipeline::thinRaster(r, 2);
    QCOMPARE(t.width, 2);
    QCOMPARE(t.height, 1);
    QCOMPARE(t.cell_m, 1.0);
    QCOMPARE(t.dz[0], 2.0f);  // (1 + 3 + 2) / 3: NaN cells left out
    QCOMPARE(t.dz[1], 5.0f);
  }

  void notAReportIsAnError() {
    QVERIFY(!report::accuracyReportHtml("{\"a\": 1}", {}));
    QVERIFY(!report::accuracyReportHtml("not json", {}));
  }

  // The PDF through the CLI: its text (pdftotext) holds the figures of report.json.
  void thePdfTextMatchesTheReport() {
#ifndef UMF_HAVE_PDF
    QSKIP("this build's CLI has no PDF writer (UMF_BUILD_GUI=OFF): the HTML tests cover it");
#endif
    const QString pdftotext = QStandardPaths::findExecutable("pdftotext");
    if (pdftotext.isEmpty()) QSKIP("pdftotext (Debian poppler-utils) is not installed");
    const std::string json_path = dir_.filePath("report.json").toStdString();
    std::ofstream(json_path) << sampleReport(35).dump(2);
    std::ofstream(dir_.filePath("figures.json").toStdString()) << sampleFigures().dump();
    const QString pdf = dir_.filePath("report.pdf");
    QProcess cli;
    cli.start(QStringLiteral(UMF_BINARY_DIR "/app/uav-mapfusion-cli"),
              {"report", QString::fromStdString(json_path), "--out", pdf, "--class-v", "0.05"});
    QVERIFY(cli.waitForFinished(60000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    QProcess text;
    text.start(pdftotext, {"-layout", pdf, "-"});
    QVERIFY(text.waitForFinished(60000));
    QString pages = QString::fromUtf8(text.readAllStandardOutput());
    // The PDF's fonts set ligatures, which pdftotext gives back as single characters.
    const std::pair<const char*, const char*> ligatures[] = {
        {"\uFB00", "ff"}, {"\uFB01", "fi"}, {"\uFB02", "fl"}, {"\uFB03", "ffi"}, {"\uFB04", "ffl"}};
    for (const auto& [ligature, letters] : ligatures)
      pages.replace(QString::fromUtf8(ligature), QString::fromLatin1(letters));
    for (const char* expected : {"Positional accuracy report", "2.8", "4.8", "5.5", "meets 5.0 cm",
                                 "GCP35", "clock_offset_uncertain", "Figure: the scene graph"})
      QVERIFY2(pages.contains(expected), expected);
    // The three figures are images in the PDF (pdfimages lists one row per image).
    const QString pdfimages = QStandardPaths::findExecutable("pdfimages");
    if (pdfimages.isEmpty()) return;
    QProcess images;
    images.start(pdfimages, {"-list", pdf});
    QVERIFY(images.waitForFinished(60000));
    const QStringList rows =
        QString::fromUtf8(images.readAllStandardOutput()).split('\n', Qt::SkipEmptyParts);
    QCOMPARE(rows.size() - 2, 3);  // two header lines
  }
};

QTEST_MAIN(TestAccuracyReport)
#include "test_accuracy_report.moc"
