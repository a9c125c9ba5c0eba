// `report`: the accuracy report of a run (its report.json) as HTML or a multi-page PDF.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_support.h"
#include "common/atomic_file.h"
#include "report/accuracy_report.h"

#ifdef UMF_HAVE_PDF
#include <QGuiApplication>

#include "widgets/html_pdf.h"
#endif

namespace umf::cli {
namespace {

std::string nowText() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  return text;
}

bool endsWith(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() &&
         text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

int writePdf(const std::string& html, const std::string& title, const std::string& path) {
#ifdef UMF_HAVE_PDF
  // A PDF needs Qt's fonts and painter, not a screen.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  int argc = 1;
  char name[] = "uav-mapfusion-cli";
  char* argv[] = {name, nullptr};
  QGuiApplication app(argc, argv);
  QString error;
  if (!widgets::writeHtmlPdf(QString::fromStdString(html), QString::fromStdString(title),
                             QString::fromStdString(path), &error)) {
    std::fprintf(stderr, "report: %s\n", error.toStdString().c_str());
    return 1;
  }
  return 0;
#else
  (void)html, (void)title;
  std::fprintf(stderr, "report: %s: PDF needs the Qt build (UMF_BUILD_GUI=ON); write .html\n",
               path.c_str());
  return 1;
#endif
}

}  // namespace

int reportCommand(const Options& options) {
  const auto out = options.value("out");
  if (options.positional.size() != 1 || !out ||
      !(endsWith(*out, ".pdf") || endsWith(*out, ".html"))) {
    std::fprintf(stderr,
                 "report: a run folder (or its report.json) and --out FILE.pdf|FILE.html are "
                 "required\n");
    return 2;
  }
  std::filesystem::path input = options.positional.front();
  std::error_code ec;
  if (std::filesystem::is_directory(input, ec)) input /= "report.json";
  std::ifstream in(input, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "report: %s: cannot read\n", input.string().c_str());
    return 1;
  }
  std::stringstream text;
  text << in.rdbuf();
  report::ReportOptions ro;
  ro.project = options.valueOr("title", input.parent_path().filename().string());
  ro.generated = nowText();
  ro.class_rmse_v_m = options.numberOr("class-v", 0.0);
  ro.class_rmse_h_m = options.numberOr("class-h", 0.0);
  // The figures' data, written by `run` beside report.json (absent: the figures are left out).
  std::string figures;
  const auto figures_path = input.parent_path() / "figures.json";
  if (std::ifstream figures_in{figures_path, std::ios::binary}) {
    std::stringstream figures_text;
    figures_text << figures_in.rdbuf();
    figures = figures_text.str();
  }
  auto html = report::accuracyReportHtml(text.str(), ro, figures);
  if (!html) {
    std::fprintf(stderr, "report: %s: %s\n", input.string().c_str(), html.error().message.c_str());
    return 1;
  }
  if (endsWith(*out, ".pdf")) {
    if (const int rc = writePdf(*html, ro.title, *out); rc != 0) return rc;
  } else if (auto ok = writeFileAtomically(*out, *html); !ok) {
    std::fprintf(stderr, "report: %s\n", ok.error().describe().c_str());
    return 1;
  }
  std::printf("written %s\n", out->c_str());
  return 0;
}

}  // namespace umf::cli
