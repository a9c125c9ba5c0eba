#include "widgets/html_pdf.h"

#include <QFile>
#include <QImage>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QRegularExpression>
#include <QSvgRenderer>
#include <QTextDocument>
#include <QUrl>

namespace umf::widgets {
namespace {

// QTextDocument does not draw inline SVG: each <svg>…</svg> becomes an <img> of the same
// size in the layout, backed by the SVG rendered at print resolution.
QString replaceSvgWithImages(const QString& html, QTextDocument& document) {
  static const QRegularExpression svg(QStringLiteral("<svg\\b.*?</svg>"),
                                      QRegularExpression::DotMatchesEverythingOption);
  QString out;
  qsizetype from = 0;
  int index = 0;
  for (auto it = svg.globalMatch(html); it.hasNext();) {
    const auto match = it.next();
    out += html.mid(from, match.capturedStart() - from);
    from = match.capturedEnd();
    QSvgRenderer renderer(match.captured().toUtf8());
    if (!renderer.isValid()) continue;
    const QSize size = renderer.defaultSize();
    constexpr int kScale = 4;  // ≈ 380 dpi at the layout's 96 dpi
    QImage image(size * kScale, QImage::Format_RGB32);
    image.fill(Qt::white);
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    renderer.render(&painter);
    painter.end();
    const QString name = QStringLiteral("umf-figure-%1.png").arg(index++);
    document.addResource(QTextDocument::ImageResource, QUrl(name), image);
    out += QStringLiteral("<img src=\"%1\" width=\"%2\" height=\"%3\">")
               .arg(name)
               .arg(size.width())
               .arg(size.height());
  }
  return out + html.mid(from);
}

}  // namespace

bool writeHtmlPdf(const QString& html, const QString& title, const QString& path, QString* error) {
  QFile probe(path);
  if (!probe.open(QIODevice::WriteOnly)) {
    if (error) *error = path + ": " + probe.errorString();
    return false;
  }
  probe.close();
  QPdfWriter writer(path);
  writer.setTitle(title);
  writer.setCreator(QStringLiteral("UAV-MapFusion"));
  writer.setPageLayout(QPageLayout(QPageSize(QPageSize::A4), QPageLayout::Portrait,
                                   QMarginsF(5, 5, 5, 5), QPageLayout::Millimeter));
  writer.setResolution(300);
  QTextDocument document;
  document.setHtml(replaceSvgWithImages(html, document));
  // print() lays the document out on the writer's pages, scaled from screen to printer
  // resolution, and numbers the pages at their foot.
  document.print(&writer);
  return true;
}

}  // namespace umf::widgets
