#pragma once
// HTML (Qt's rich-text subset: headings, paragraphs, tables, lists) printed to a multi-page A4
// PDF with QTextDocument and QPdfWriter, pages numbered at their foot; inline SVG figures are
// rendered to images. Needs a QGuiApplication.
#include <QString>

namespace umf::widgets {

/// False with `error` set when the file cannot be written.
bool writeHtmlPdf(const QString& html, const QString& title, const QString& path, QString* error);

}  // namespace umf::widgets
