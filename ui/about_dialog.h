#pragma once
#include <QDialog>

namespace umf {
namespace ui {

/// Lists the application's version and those of Qt, VTK and the engine's libraries.
class AboutDialog : public QDialog {
  Q_OBJECT
 public:
  explicit AboutDialog(QWidget* parent = nullptr);
  /// "Library version" lines shown in the dialog.
  static QStringList versionLines();
};

}  // namespace ui
}  // namespace umf
