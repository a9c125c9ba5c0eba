#include "ui/preferences_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QSettings>

#include "ui/language.h"

namespace umf {
namespace ui {

PreferencesDialog::PreferencesDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Preferences"));
  auto* layout = new QFormLayout(this);
  language_ = new QComboBox;
  language_->setObjectName(QStringLiteral("language"));
  language_->addItem(tr("System language"), QString());
  language_->addItem(QStringLiteral("English"), QStringLiteral("en"));
  language_->addItem(QStringLiteral("简体中文"), QStringLiteral("zh_CN"));
  const QString current = QSettings().value(QStringLiteral("ui/language")).toString();
  language_->setCurrentIndex(std::max(0, language_->findData(current)));
  layout->addRow(tr("Language:"), language_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &PreferencesDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addRow(buttons);
}

void PreferencesDialog::accept() {
  const QString code = language_->currentData().toString();
  QSettings().setValue(QStringLiteral("ui/language"), code);
  // Open windows retranslate at once (their LanguageChange events), no restart needed.
  if (code != applicationLanguage()) setApplicationLanguage(code);
  QDialog::accept();
}

}  // namespace ui
}  // namespace umf
