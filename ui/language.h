#pragma once
// The application's language: the catalogues compiled in under :/i18n, switched while the
// application runs (Qt then sends QEvent::LanguageChange to every widget, which retranslates).
#include <QString>
#include <QStringList>

namespace umf::ui {

/// Installs the catalogue of `code` ("zh_CN", "en"; empty: the system's language) in place of
/// the one installed before, and remembers it as the current language. English needs none;
/// false when `code` names a language without a catalogue (English then shows).
bool setApplicationLanguage(const QString& code);
/// The code last given to setApplicationLanguage (empty: the system's language).
QString applicationLanguage();
/// The codes of the compiled-in catalogues, English first.
QStringList availableLanguages();

}  // namespace umf::ui
