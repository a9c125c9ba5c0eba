#pragma once
// A Qt6 QOpenGLWidget hosting a VTK renderer through vtkGenericOpenGLRenderWindow (Debian's
// VTK Qt widget module is built for Qt5 and is never linked). Shows one point cloud with
// several colour modes, orbit / pan / zoom camera control, picking, eye-dome lighting and a
// level-of-detail subset drawn while the camera moves.
// VTK stays behind a pimpl: including this header pulls in no VTK header.
#include <QColor>
#include <QOpenGLWidget>
#include <QString>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "common/point_cloud.h"

namespace umf {
namespace widgets {

enum class ColorMode { Rgb, Height, Intensity, Session, Scalar };
enum class ViewDirection { Top, Front, Side, Iso };

struct PickResult {
  int64_t index = -1;        ///< index into the cloud given to setCloud()
  Eigen::Vector3f position;  ///< the picked point, cloud frame
  float intensity = 0.f;
  uint32_t rgb = 0;
  uint16_t session_id = 0;
  double time_s = NAN;               ///< the point's time, when the cloud has times
  std::map<QString, float> scalars;  ///< every scalar field's value at that point
  double screen_distance_px = 0.0;
};

/// A line strip drawn over the cloud (trajectories, loop edges), cloud frame.
struct Polyline {
  std::vector<Eigen::Vector3f> points;
  QColor color;
};

/// A marked position over the cloud (e.g. a surveyed checkpoint): a dot in its colour and a
/// text label beside it, cloud frame.
struct Marker {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  QColor color;
  QString label;
};

class PointCloudViewport : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit PointCloudViewport(QWidget* parent = nullptr);
  ~PointCloudViewport() override;

  /// Replaces the shown cloud (copied into VTK arrays) and fits the camera to it (unless
  /// `fit_camera` is false: a recomputed map keeps the user's view).
  void setCloud(const PointCloud& cloud, bool fit_camera = true);
  const PointCloud& cloud() const;
  /// Adds or replaces a named per-point scalar field (size must equal the cloud's); NaN values
  /// are drawn grey. The colour range is the data's unless `fixed_range` is given.
  bool setScalarField(const QString& name, const std::vector<float>& values,
                      std::optional<std::pair<double, double>> fixed_range = std::nullopt);
  QStringList scalarFieldNames() const;
  /// Colours of the Session mode for these ids (others keep the palette colour).
  void setSessionColors(const std::map<uint16_t, QColor>& colors);
  QColor sessionColorOf(uint16_t session_id) const;
  /// Replaces the overlay lines (empty: none); they keep their colours in every mode.
  void setOverlayLines(const std::vector<Polyline>& lines, float width_px = 2.0f);
  size_t overlayLineCount() const;
  /// Replaces the markers (empty: none); drawn as round dots of `size_px` with their labels.
  void setMarkers(const std::vector<Marker>& markers, float size_px = 14.0f);
  size_t markerCount() const;
  size_t pointCount() const;

  void setColorMode(ColorMode mode, const QString& scalar_name = {});
  ColorMode colorMode() const;
  /// Value range mapped onto the colour bar in the current scalar mode.
  std::pair<double, double> colorRange() const;
  void setPointSize(float pixels);
  float pointSize() const;
  void setEyeDomeLighting(bool enabled);
  bool eyeDomeLighting() const;
  void setBackground(const QColor& color);

  /// Most points drawn while the camera moves; the whole cloud is drawn when it stops.
  void setInteractivePointBudget(size_t points);
  size_t lodPointCount() const;
  void setInteracting(bool interacting);
  bool interacting() const;

  void fitAll();
  void setView(ViewDirection direction);
  void orbit(double degrees_azimuth, double degrees_elevation);
  void pan(double dx_px, double dy_px);
  void zoom(double factor);

  /// Nearest cloud point to a widget position within `tolerance_px`, or nothing.
  std::optional<PickResult> pick(const QPoint& widget_pos, double tolerance_px = 6.0) const;
  /// Widget position of a cloud-frame point (for tests and overlays).
  QPointF project(const Eigen::Vector3f& point) const;

  /// Milliseconds of the last full render.
  double lastFrameMs() const;

 Q_SIGNALS:
  void pointPicked(const umf::widgets::PickResult& result);
  /// A left click (no drag) at this widget position, whether or not a point is under it.
  void clicked(const QPoint& widget_pos);
  void frameRendered(double milliseconds);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeGL(int w, int h) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  /// The camera's world-to-clip matrix for the widget's current aspect ratio.
  Eigen::Matrix4d worldToClip() const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The colour the Session mode gives a session id (1, 2, 3, …; wraps after twelve).
QColor sessionColor(uint16_t session_id);

/// Sets the OpenGL 3.2 core default surface format VTK needs; call before QApplication.
void setDefaultSurfaceFormatForVtk();

/// VTK's version, for the About dialog.
QString vtkVersionString();

}  // namespace widgets
}  // namespace umf
