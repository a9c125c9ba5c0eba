#include "ui/about_dialog.h"

#include <QDialogButtonBox>
#include <QLabel>
#include <QVBoxLayout>
#include <QtGlobal>

#include "common/versions.h"
#include "widgets/point_cloud_viewport.h"

namespace umf {
namespace ui {

QStringList AboutDialog::versionLines() {
  QStringList lines;
  lines << QStringLiteral("Qt %1").arg(QString::fromLatin1(qVersion()));
  lines << QStringLiteral("VTK %1").arg(widgets::vtkVersionString());
  for (const auto& [name, version] : coreLibraryVersions())
    lines << QStringLiteral("%1 %2").arg(QString::fromStdString(name),
                                         QString::fromStdString(version));
  return lines;
}

AboutDialog::AboutDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("About UAV-MapFusion"));
  auto* layout = new QVBoxLayout(this);
  auto* title =
      new QLabel(tr("<h2>UAV-MapFusion %1</h2><p>RTK-aligned, uncertainty-aware coarse-to-fine "
                    "multi-session UAV LiDAR mapping.</p>")
                     .arg(QString::fromStdString(projectVersion())));
  title->setWordWrap(true);
  layout->addWidget(title);
  auto* versions = new QLabel(tr("<b>Built with</b><br>%1").arg(versionLines().join("<br>")));
  versions->setObjectName(QStringLiteral("versions"));
  versions->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(versions);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
}

}  // namespace ui
}  // namespace umf
