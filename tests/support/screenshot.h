#pragma once
// Headless screenshot harness for GUI tests: grab a widget (OpenGL content included), save the
// PNG into the test-artifacts folder for people to look at, and measure its pixels.
#include <QColor>
#include <QDir>
#include <QImage>
#include <QOpenGLWidget>
#include <QString>
#include <QWidget>

namespace umf::test {

inline QString artifactPath(const QString& name) {
  QDir().mkpath(QStringLiteral(UMF_TEST_ARTIFACTS));
  return QStringLiteral(UMF_TEST_ARTIFACTS "/") + name;
}

/// Grabs `widget` (framebuffer for GL widgets), saves it as artifacts/<name>.png, returns it.
inline QImage grabAndSave(QWidget* widget, const QString& name) {
  QImage image;
  if (auto* gl = qobject_cast<QOpenGLWidget*>(widget))
    image = gl->grabFramebuffer();
  else
    image = widget->grab().toImage();
  image = image.convertToFormat(QImage::Format_RGB32);
  image.save(artifactPath(name + QStringLiteral(".png")));
  return image;
}

inline bool near(const QColor& a, const QColor& b, int tolerance) {
  return std::abs(a.red() - b.red()) <= tolerance && std::abs(a.green() - b.green()) <= tolerance &&
         std::abs(a.blue() - b.blue()) <= tolerance;
}

/// Pixels of `image` (optionally within `rect`) farther than `tolerance` from `background`.
inline int countNonBackground(const QImage& image, const QColor& background, int tolerance = 12,
                              QRect rect = {}) {
  if (rect.isNull()) rect = image.rect();
  int count = 0;
  for (int y = rect.top(); y <= rect.bottom(); ++y)
    for (int x = rect.left(); x <= rect.right(); ++x)
      if (!near(image.pixelColor(x, y), background, tolerance)) ++count;
  return count;
}

/// Mean colour of the non-background pixels in a square around `center`.
inline QColor meanColorAround(const QImage& image, QPoint center, int radius,
                              const QColor& background) {
  long r = 0, g = 0, b = 0, n = 0;
  for (int y = center.y() - radius; y <= center.y() + radius; ++y)
    for (int x = center.x() - radius; x <= center.x() + radius; ++x) {
      if (!image.rect().contains(x, y)) continue;
      const QColor c = image.pixelColor(x, y);
      if (near(c, background, 12)) continue;
      r += c.red(), g += c.green(), b += c.blue(), ++n;
    }
  if (n == 0) return background;
  return QColor(int(r / n), int(g / n), int(b / n));
}

}  // namespace umf::test
