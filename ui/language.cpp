#include "ui/language.h"

#include <QCoreApplication>
#include <QDir>
#include <QLibraryInfo>
#include <QLocale>
#include <QPointer>
#include <QTranslator>

namespace umf::ui {
namespace {

struct Installed {
  QString code;
  QPointer<QTranslator> ours, qt;  // this application's catalogue, Qt's own (dialog buttons)
};

Installed& installed() {
  static Installed state;
  return state;
}

void remove(QPointer<QTranslator>& translator) {
  if (!translator) return;
  QCoreApplication::removeTranslator(translator);
  delete translator;
}

}  // namespace

bool setApplicationLanguage(const QString& code) {
  Installed& state = installed();
  remove(state.ours);
  remove(state.qt);
  state.code = code;
  const QLocale locale = code.isEmpty() ? QLocale::system() : QLocale(code);
  if (locale.language() == QLocale::English || locale.language() == QLocale::C) return true;
  auto* ours = new QTranslator(QCoreApplication::instance());
  if (!ours->load(locale, QStringLiteral("uav-mapfusion"), QStringLiteral("_"),
                  QStringLiteral(":/i18n"))) {
    delete ours;
    return false;
  }
  QCoreApplication::installTranslator(ours);
  state.ours = ours;
  // Qt's own strings (Ok / Cancel, file dialogs) where Debian's qt6-translations-l10n is installed.
  auto* qt = new QTranslator(QCoreApplication::instance());
  if (qt->load(locale, QStringLiteral("qtbase"), QStringLiteral("_"),
               QLibraryInfo::path(QLibraryInfo::TranslationsPath))) {
    QCoreApplication::installTranslator(qt);
    state.qt = qt;
  } else {
    delete qt;
  }
  return true;
}

QString applicationLanguage() {
  return installed().code;
}

QStringList availableLanguages() {
  QStringList codes = {QStringLiteral("en")};
  for (const QString& file : QDir(QStringLiteral(":/i18n")).entryList({QStringLiteral("*.qm")})) {
    QString code = file;
    code.remove(QStringLiteral("uav-mapfusion_")).remove(QStringLiteral(".qm"));
    codes << code;
  }
  return codes;
}

}  // namespace umf::ui
