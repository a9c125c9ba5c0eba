#pragma once
// The accuracy report a survey engineer hands over with the map, from a run's report.json:
// warnings first, the checkpoint accuracy (ASPRS Positional Accuracy Standards, Edition 2,
// 2023: RMSE only, at least 30 checkpoints, the checkpoints' own accuracy folded in), then
// sessions and RTK, the scene graph, the strip-overlap agreement and how it was processed.
// HTML that a browser shows and that the GUI and the CLI print to PDF (Qt's QTextDocument).
#include <string>

#include "common/error.h"

namespace umf::report {

struct ReportOptions {
  std::string title = "Positional accuracy report";
  std::string project;  ///< the project's name, or the run folder
  /// The accuracy class tested against (RMSE, metres); 0: none chosen, only the figures.
  double class_rmse_v_m = 0.0, class_rmse_h_m = 0.0;
  std::string generated;  ///< when (ISO date / time), as the caller's clock says
};

/// The report for `report_json` (the text of a run's report.json) with the figures drawn from
/// `figures_json` (figures.json's text; empty: the figures are left out, the scene graph's is
/// drawn from report.json alone). Figures are inline SVG. An error says what is malformed.
Expected<std::string> accuracyReportHtml(const std::string& report_json,
                                         const ReportOptions& options,
                                         const std::string& figures_json = {});

}  // namespace umf::report
