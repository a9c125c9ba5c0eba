#pragma once
#include <QDialog>

class QComboBox;

namespace umf {
namespace ui {

/// Application settings: the UI language (system, English, Simplified Chinese).
class PreferencesDialog : public QDialog {
  Q_OBJECT
 public:
  explicit PreferencesDialog(QWidget* parent = nullptr);
  /// Stores the choice in QSettings ("ui/language": "", "en" or "zh_CN").
  void accept() override;

 private:
  QComboBox* language_ = nullptr;
};

}  // namespace ui
}  // namespace umf
