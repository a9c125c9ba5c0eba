#include "point_cloud_viewport.h"

#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkEDLShading.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkIdTypeArray.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkOpenGLRenderer.h>
#include <vtkOpenGLState.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderStepsPass.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVersion.h>

#include <fontconfig/fontconfig.h>
#include <algorithm>
#include <map>

#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace umf {
namespace widgets {
namespace {

// VTK's built-in fonts cover Latin only: a title in Greek or Chinese (a translated field name)
// needs a font file that has its glyphs. Fontconfig's best sans-serif match covering every
// character of `text`, "" for ASCII or when no installed font covers it. Cached per text.
std::string fontFileFor(const QString& text) {
  if (std::all_of(text.begin(), text.end(), [](QChar c) { return c.unicode() < 128; })) return {};
  static std::map<QString, std::string> cache;  // the GUI thread's only
  if (const auto it = cache.find(text); it != cache.end()) return it->second;
  std::string file;
  FcCharSet* wanted = FcCharSetCreate();
  for (const uint code : text.toUcs4()) FcCharSetAddChar(wanted, code);
  FcPattern* pattern = FcNameParse(reinterpret_cast<const FcChar8*>("sans-serif"));
  FcPatternAddCharSet(pattern, FC_CHARSET, wanted);
  FcConfigSubstitute(nullptr, pattern, FcMatchPattern);
  FcDefaultSubstitute(pattern);
  FcResult result = FcResultNoMatch;
  if (FcPattern* match = FcFontMatch(nullptr, pattern, &result)) {
    FcChar8* path = nullptr;
    FcCharSet* has = nullptr;
    if (FcPatternGetString(match, FC_FILE, 0, &path) == FcResultMatch &&
        FcPatternGetCharSet(match, FC_CHARSET, 0, &has) == FcResultMatch &&
        FcCharSetIsSubset(wanted, has))
      file = reinterpret_cast<const char*>(path);
    FcPatternDestroy(match);
  }
  FcPatternDestroy(pattern);
  FcCharSetDestroy(wanted);
  return cache[text] = file;
}

void useFontFor(vtkTextProperty* property, const QString& text) {
  const std::string file = fontFileFor(text);
  if (file.empty()) {
    property->SetFontFamily(VTK_ARIAL);
  } else {
    property->SetFontFamily(VTK_FONT_FILE);
    property->SetFontFile(file.c_str());
  }
}

template <class T>
using Ptr = vtkSmartPointer<T>;

// Distinct colours for sessions 1, 2, 3, ... (wraps after twelve).
constexpr unsigned char kSessionPalette[12][3] = {
    {230, 25, 75},  {60, 180, 75},  {0, 130, 200},   {245, 130, 48}, {145, 30, 180}, {70, 240, 240},
    {240, 50, 230}, {210, 245, 60}, {250, 190, 212}, {0, 128, 128},  {170, 110, 40}, {128, 0, 0}};

// Indices of a spatially uniform subset of at most `budget` points: one point per voxel of a
// grid whose cell grows until the subset fits.
std::vector<vtkIdType> uniformSubset(const PointCloud& cloud, size_t budget) {
  std::vector<vtkIdType> keep;
  if (cloud.size() <= budget) return keep;  // empty means "all points"
  Eigen::Vector3f lo, hi;
  cloud.bounds(lo, hi);
  const Eigen::Vector3f extent = (hi - lo).cwiseMax(1e-3f);
  double cell = std::cbrt(double(extent.x()) * extent.y() * extent.z() / double(budget));
  cell = std::max(cell, 1e-3);
  for (int attempt = 0; attempt < 20; ++attempt) {
    std::unordered_map<uint64_t, vtkIdType> first_in_cell;
    first_in_cell.reserve(budget * 2);
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f r = (cloud.points[i] - lo) / float(cell);
      const uint64_t key = (uint64_t(r.x()) << 42) ^ (uint64_t(r.y()) << 21) ^ uint64_t(r.z());
      first_in_cell.emplace(key, vtkIdType(i));
    }
    if (first_in_cell.size() <= budget) {
      keep.reserve(first_in_cell.size());
      for (const auto& [key, index] : first_in_cell) keep.push_back(index);
      std::sort(keep.begin(), keep.end());
      return keep;
    }
    cell *= 1.25;
  }
  return keep;
}

}  // namespace

QColor sessionColor(uint16_t session_id) {
  const auto& c = kSessionPalette[(std::max<int>(session_id, 1) - 1) % 12];
  return QColor(c[0], c[1], c[2]);
}

struct PointCloudViewport::Impl {
  PointCloud cloud;
  std::map<QString, std::vector<float>> scalars;
  std::map<QString, std::pair<double, double>> fixed_ranges;  ///< per scalar, else data range
  std::map<uint16_t, QColor> session_colors;                  ///< the user's, over the palette
  std::vector<vtkIdType> lod_indices;  // empty: the LOD actor shows every point
  size_t lod_budget = 300000;          // llvmpipe draws ~1.6 M points/s: ~0.2 s per moving frame

  Ptr<vtkGenericOpenGLRenderWindow> window;
  Ptr<vtkOpenGLRenderer> renderer;
  Ptr<vtkPolyData> full_data, lod_data;
  Ptr<vtkPolyDataMapper> full_mapper, lod_mapper;
  Ptr<vtkActor> full_actor, lod_actor, lines_actor;
  Ptr<vtkPolyDataMapper> lines_mapper;
  size_t overlay_lines = 0;
  Ptr<vtkActor> markers_actor;
  Ptr<vtkPolyDataMapper> markers_mapper;
  std::vector<Ptr<vtkBillboardTextActor3D>> marker_labels;
  size_t marker_count = 0;
  Ptr<vtkLookupTable> lut;
  Ptr<vtkScalarBarActor> scalar_bar;
  Ptr<vtkRenderStepsPass> basic_passes;
  Ptr<vtkEDLShading> edl_pass;

  ColorMode mode = ColorMode::Height;
  QString scalar_name;
  std::pair<double, double> range{0.0, 1.0};
  float point_size = 2.0f;
  bool edl = false;
  bool interacting = false;
  double last_frame_ms = 0.0;
  QColor background{25, 28, 34};

  QPoint last_mouse;
  Qt::MouseButton drag_button = Qt::NoButton;
  QPoint press_pos;

  void build();
  Ptr<vtkPolyData> makePolyData(const std::vector<vtkIdType>& subset) const;
  void applyColors();
  void colorize(vtkPolyData* data, const std::vector<vtkIdType>& subset);
  const std::vector<float>* activeScalar(std::vector<float>& storage) const;
  void updateVisibility();
};

Ptr<vtkPolyData> PointCloudViewport::Impl::makePolyData(
    const std::vector<vtkIdType>& subset) const {
  const vtkIdType n = subset.empty() ? vtkIdType(cloud.size()) : vtkIdType(subset.size());
  auto points = Ptr<vtkPoints>::New();
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(n);
  auto offsets = Ptr<vtkIdTypeArray>::New();
  auto connectivity = Ptr<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i) {
    const auto& p = cloud.points[subset.empty() ? size_t(i) : size_t(subset[i])];
    points->SetPoint(i, p.x(), p.y(), p.z());
    offsets->SetValue(i, i);
    connectivity->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  auto verts = Ptr<vtkCellArray>::New();
  verts->SetData(offsets, connectivity);
  auto data = Ptr<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetVerts(verts);
  return data;
}

const std::vector<float>* PointCloudViewport::Impl::activeScalar(
    std::vector<float>& storage) const {
  switch (mode) {
    case ColorMode::Height:
      storage.resize(cloud.size());
      for (size_t i = 0; i < cloud.size(); ++i) storage[i] = cloud.points[i].z();
      return &storage;
    case ColorMode::Intensity:
      return cloud.hasIntensity() ? &cloud.intensity : nullptr;
    case ColorMode::Scalar: {
      auto it = scalars.find(scalar_name);
      return it == scalars.end() ? nullptr : &it->second;
    }
    default:
      return nullptr;
  }
}

void PointCloudViewport::Impl::colorize(vtkPolyData* data, const std::vector<vtkIdType>& subset) {
  const vtkIdType n = data->GetNumberOfPoints();
  auto source = [&](vtkIdType i) { return subset.empty() ? size_t(i) : size_t(subset[i]); };
  auto colors = Ptr<vtkUnsignedCharArray>::New();
  colors->SetName("colors");
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(n);
  std::vector<float> storage;
  const std::vector<float>* values = activeScalar(storage);
  unsigned char rgb[3];
  for (vtkIdType i = 0; i < n; ++i) {
    const size_t s = source(i);
    if (mode == ColorMode::Rgb && cloud.hasRgb()) {
      const uint32_t c = cloud.rgb[s];
      rgb[0] = (c >> 16) & 0xff, rgb[1] = (c >> 8) & 0xff, rgb[2] = c & 0xff;
    } else if (mode == ColorMode::Session && cloud.hasSession()) {
      const auto custom = session_colors.find(cloud.session_id[s]);
      if (custom != session_colors.end()) {
        rgb[0] = uint8_t(custom->second.red()), rgb[1] = uint8_t(custom->second.green()),
        rgb[2] = uint8_t(custom->second.blue());
      } else {
        const auto& c = kSessionPalette[(std::max<int>(cloud.session_id[s], 1) - 1) % 12];
        rgb[0] = c[0], rgb[1] = c[1], rgb[2] = c[2];
      }
    } else if (values && !std::isfinite((*values)[s])) {
      rgb[0] = rgb[1] = rgb[2] = 110;  // no value here (e.g. outside an overlap)
    } else if (values) {
      double color[3];
      lut->GetColor((*values)[s], color);
      for (int k = 0; k < 3; ++k) rgb[k] = static_cast<unsigned char>(std::lround(color[k] * 255));
    } else {
      rgb[0] = rgb[1] = rgb[2] = 200;
    }
    colors->SetTypedTuple(i, rgb);
  }
  data->GetPointData()->SetScalars(colors);
}

void PointCloudViewport::Impl::applyColors() {
  std::vector<float> storage;
  const std::vector<float>* values = activeScalar(storage);
  const auto fixed = fixed_ranges.find(scalar_name);
  if (values && mode == ColorMode::Scalar && fixed != fixed_ranges.end()) {
    range = fixed->second;
  } else if (values && !values->empty()) {
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    for (float v : *values)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    if (lo > hi) lo = 0.f, hi = 1.f;
    range = {lo, hi > lo ? double(hi) : double(lo) + 1.0};
  } else {
    range = {0.0, 1.0};
  }
  lut->SetTableRange(range.first, range.second);
  lut->Build();
  colorize(full_data, {});
  colorize(lod_data, lod_indices);
  scalar_bar->SetVisibility(values != nullptr);
  const char* title = mode == ColorMode::Height      ? "Height (m)"
                      : mode == ColorMode::Intensity ? "Intensity"
                                                     : "";
  const QString shown = mode == ColorMode::Scalar ? scalar_name : QString::fromLatin1(title);
  useFontFor(scalar_bar->GetTitleTextProperty(), shown);
  scalar_bar->SetTitle(shown.toUtf8().constData());
  full_data->Modified();
  lod_data->Modified();
}

void PointCloudViewport::Impl::build() {
  lod_indices = uniformSubset(cloud, lod_budget);
  full_data = makePolyData({});
  lod_data = lod_indices.empty() ? full_data : makePolyData(lod_indices);
  full_mapper->SetInputData(full_data);
  lod_mapper->SetInputData(lod_data);
  applyColors();
  updateVisibility();
}

void PointCloudViewport::Impl::updateVisibility() {
  const bool use_lod = interacting && !lod_indices.empty();
  full_actor->SetVisibility(!use_lod);
  lod_actor->SetVisibility(use_lod);
}

PointCloudViewport::PointCloudViewport(QWidget* parent) : QOpenGLWidget(parent), impl_(new Impl) {
  auto& d = *impl_;
  d.renderer = Ptr<vtkOpenGLRenderer>::New();
  d.full_mapper = Ptr<vtkPolyDataMapper>::New();
  d.lod_mapper = Ptr<vtkPolyDataMapper>::New();
  for (auto* mapper : {d.full_mapper.Get(), d.lod_mapper.Get()}) {
    mapper->SetColorModeToDirectScalars();
    mapper->SetScalarModeToUsePointData();
  }
  d.full_actor = Ptr<vtkActor>::New();
  d.lod_actor = Ptr<vtkActor>::New();
  d.full_actor->SetMapper(d.full_mapper);
  d.lod_actor->SetMapper(d.lod_mapper);
  d.renderer->AddActor(d.full_actor);
  d.renderer->AddActor(d.lod_actor);
  // Overlays keep their own colours (direct RGB scalars) in every colour mode, unlit.
  auto add_overlay = [&](Ptr<vtkPolyDataMapper>& mapper, Ptr<vtkActor>& actor, bool per_cell) {
    mapper = Ptr<vtkPolyDataMapper>::New();
    mapper->SetColorModeToDirectScalars();
    if (per_cell)
      mapper->SetScalarModeToUseCellData();
    else
      mapper->SetScalarModeToUsePointData();
    mapper->SetInputData(Ptr<vtkPolyData>::New());
    actor = Ptr<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetLighting(false);
    d.renderer->AddActor(actor);
  };
  add_overlay(d.lines_mapper, d.lines_actor, true);
  add_overlay(d.markers_mapper, d.markers_actor, false);
  d.markers_actor->GetProperty()->SetRenderPointsAsSpheres(true);
  d.lut = Ptr<vtkLookupTable>::New();
  d.lut->SetHueRange(0.667, 0.0);  // blue (low) to red (high)
  d.lut->SetNumberOfTableValues(256);
  d.lut->Build();
  d.scalar_bar = Ptr<vtkScalarBarActor>::New();
  d.scalar_bar->SetLookupTable(d.lut);
  d.scalar_bar->SetNumberOfLabels(5);
  d.scalar_bar->SetPosition(0.90, 0.10);
  d.scalar_bar->SetWidth(0.08);
  d.scalar_bar->SetHeight(0.8);
  d.scalar_bar->GetLabelTextProperty()->SetFontSize(12);
  d.renderer->AddViewProp(d.scalar_bar);
  d.full_data = Ptr<vtkPolyData>::New();
  d.lod_data = d.full_data;
  d.basic_passes = Ptr<vtkRenderStepsPass>::New();
  d.edl_pass = Ptr<vtkEDLShading>::New();
  d.edl_pass->SetDelegatePass(d.basic_passes);
  setPointSize(d.point_size);
  setBackground(d.background);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(200, 150);
}

PointCloudViewport::~PointCloudViewport() {
  if (impl_->window) {
    makeCurrent();
    impl_->window->Finalize();
    doneCurrent();
  }
}

void PointCloudViewport::setCloud(const PointCloud& cloud, bool fit_camera) {
  impl_->cloud = cloud;
  impl_->scalars.clear();
  impl_->fixed_ranges.clear();
  impl_->build();
  if (fit_camera)
    fitAll();
  else
    update();
}

const PointCloud& PointCloudViewport::cloud() const {
  return impl_->cloud;
}

bool PointCloudViewport::setScalarField(const QString& name, const std::vector<float>& values,
                                        std::optional<std::pair<double, double>> fixed_range) {
  if (values.size() != impl_->cloud.size()) return false;
  impl_->scalars[name] = values;
  if (fixed_range)
    impl_->fixed_ranges[name] = *fixed_range;
  else
    impl_->fixed_ranges.erase(name);
  if (impl_->mode == ColorMode::Scalar && impl_->scalar_name == name) impl_->applyColors();
  return true;
}

void PointCloudViewport::setOverlayLines(const std::vector<Polyline>& lines, float width_px) {
  auto points = Ptr<vtkPoints>::New();
  auto cells = Ptr<vtkCellArray>::New();
  auto colors = Ptr<vtkUnsignedCharArray>::New();
  colors->SetNumberOfComponents(3);
  colors->SetName("colors");
  size_t drawn = 0;
  for (const auto& line : lines) {
    if (line.points.size() < 2) continue;
    cells->InsertNextCell(vtkIdType(line.points.size()));
    for (const auto& p : line.points) cells->InsertCellPoint(points->InsertNextPoint(p.data()));
    const unsigned char rgb[3] = {static_cast<unsigned char>(line.color.red()),
                                  static_cast<unsigned char>(line.color.green()),
                                  static_cast<unsigned char>(line.color.blue())};
    colors->InsertNextTypedTuple(rgb);
    ++drawn;
  }
  auto data = Ptr<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetLines(cells);
  data->GetCellData()->SetScalars(colors);
  impl_->lines_mapper->SetInputData(data);
  impl_->lines_actor->GetProperty()->SetLineWidth(width_px);
  impl_->overlay_lines = drawn;
  update();
}

void PointCloudViewport::setSessionColors(const std::map<uint16_t, QColor>& colors) {
  impl_->session_colors = colors;
  if (impl_->mode == ColorMode::Session) impl_->applyColors();
  update();
}

QColor PointCloudViewport::sessionColorOf(uint16_t session_id) const {
  const auto it = impl_->session_colors.find(session_id);
  return it != impl_->session_colors.end() ? it->second : sessionColor(session_id);
}

void PointCloudViewport::setMarkers(const std::vector<Marker>& markers, float size_px) {
  auto& d = *impl_;
  auto points = Ptr<vtkPoints>::New();
  auto cells = Ptr<vtkCellArray>::New();
  auto colors = Ptr<vtkUnsignedCharArray>::New();
  colors->SetNumberOfComponents(3);
  colors->SetName("colors");
  for (const auto& label : d.marker_labels) d.renderer->RemoveActor(label);
  d.marker_labels.clear();
  for (const auto& m : markers) {
    const vtkIdType id = points->InsertNextPoint(m.position.data());
    cells->InsertNextCell(1, &id);
    const unsigned char rgb[3] = {static_cast<unsigned char>(m.color.red()),
                                  static_cast<unsigned char>(m.color.green()),
                                  static_cast<unsigned char>(m.color.blue())};
    colors->InsertNextTypedTuple(rgb);
    if (m.label.isEmpty()) continue;
    auto label = Ptr<vtkBillboardTextActor3D>::New();
    label->SetInput(m.label.toUtf8().constData());
    label->SetPosition(double(m.position.x()), double(m.position.y()), double(m.position.z()));
    label->SetDisplayOffset(int(size_px), int(size_px / 2));
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetColor(1.0, 1.0, 1.0);
    label->GetTextProperty()->SetBackgroundColor(0.1, 0.1, 0.1);
    label->GetTextProperty()->SetBackgroundOpacity(0.6);
    d.renderer->AddActor(label);
    d.marker_labels.push_back(label);
  }
  auto data = Ptr<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetVerts(cells);
  data->GetPointData()->SetScalars(colors);
  d.markers_mapper->SetInputData(data);
  d.markers_actor->GetProperty()->SetPointSize(size_px);
  d.marker_count = markers.size();
  update();
}

size_t PointCloudViewport::markerCount() const {
  return impl_->marker_count;
}

size_t PointCloudViewport::overlayLineCount() const {
  return impl_->overlay_lines;
}

QStringList PointCloudViewport::scalarFieldNames() const {
  QStringList names;
  for (const auto& [name, values] : impl_->scalars) names << name;
  return names;
}

size_t PointCloudViewport::pointCount() const {
  return impl_->cloud.size();
}

void PointCloudViewport::setColorMode(ColorMode mode, const QString& scalar_name) {
  impl_->mode = mode;
  impl_->scalar_name = scalar_name;
  impl_->applyColors();
  update();
}

ColorMode PointCloudViewport::colorMode() const {
  return impl_->mode;
}
std::pair<double, double> PointCloudViewport::colorRange() const {
  return impl_->range;
}

void PointCloudViewport::setPointSize(float pixels) {
  impl_->point_size = std::clamp(pixels, 1.0f, 20.0f);
  impl_->full_actor->GetProperty()->SetPointSize(impl_->point_size);
  impl_->lod_actor->GetProperty()->SetPointSize(impl_->point_size);
  update();
}

float PointCloudViewport::pointSize() const {
  return impl_->point_size;
}

void PointCloudViewport::setEyeDomeLighting(bool enabled) {
  impl_->edl = enabled;
  impl_->renderer->SetPass(enabled ? static_cast<vtkRenderPass*>(impl_->edl_pass) : nullptr);
  update();
}

bool PointCloudViewport::eyeDomeLighting() const {
  return impl_->edl;
}

void PointCloudViewport::setBackground(const QColor& color) {
  impl_->background = color;
  impl_->renderer->SetBackground(color.redF(), color.greenF(), color.blueF());
  // Opaque: Qt composites the widget's framebuffer, a transparent clear would show through.
  impl_->renderer->SetBackgroundAlpha(1.0);
  update();
}

void PointCloudViewport::setInteractivePointBudget(size_t points) {
  impl_->lod_budget = std::max<size_t>(points, 1000);
  impl_->build();
  update();
}

size_t PointCloudViewport::lodPointCount() const {
  return impl_->lod_indices.empty() ? impl_->cloud.size() : impl_->lod_indices.size();
}

void PointCloudViewport::setInteracting(bool interacting) {
  impl_->interacting = interacting;
  impl_->updateVisibility();
  update();
}

bool PointCloudViewport::interacting() const {
  return impl_->interacting;
}

void PointCloudViewport::fitAll() {
  impl_->renderer->ResetCamera();
  impl_->renderer->ResetCameraClippingRange();
  update();
}

void PointCloudViewport::setView(ViewDirection direction) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetFocalPoint(0, 0, 0);
  switch (direction) {
    case ViewDirection::Top:
      camera->SetPosition(0, 0, 1), camera->SetViewUp(0, 1, 0);
      break;
    case ViewDirection::Front:
      camera->SetPosition(0, -1, 0), camera->SetViewUp(0, 0, 1);
      break;
    case ViewDirection::Side:
      camera->SetPosition(1, 0, 0), camera->SetViewUp(0, 0, 1);
      break;
    case ViewDirection::Iso:
      camera->SetPosition(1, -1, 1), camera->SetViewUp(0, 0, 1);
      break;
  }
  fitAll();
}

void PointCloudViewport::orbit(double degrees_azimuth, double degrees_elevation) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->Azimuth(degrees_azimuth);
  camera->Elevation(degrees_elevation);
  camera->OrthogonalizeViewUp();
  impl_->renderer->ResetCameraClippingRange();
  update();
}

void PointCloudViewport::pan(double dx_px, double dy_px) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  double focal[3], position[3], up[3];
  camera->GetFocalPoint(focal);
  camera->GetPosition(position);
  camera->GetViewUp(up);
  const Eigen::Vector3d f(focal), p(position), u(up);
  const Eigen::Vector3d forward = (f - p).normalized();
  const Eigen::Vector3d right = forward.cross(u).normalized();
  const Eigen::Vector3d true_up = right.cross(forward);
  // World size of one pixel at the focal distance.
  const double view_height = 2.0 * (f - p).norm() * std::tan(camera->GetViewAngle() * M_PI / 360.0);
  const double metres_per_px = view_height / std::max(1, height());
  const Eigen::Vector3d shift = (-dx_px * right + dy_px * true_up) * metres_per_px;
  const Eigen::Vector3d nf = f + shift, np = p + shift;
  camera->SetFocalPoint(nf.data());
  camera->SetPosition(np.data());
  impl_->renderer->ResetCameraClippingRange();
  update();
}

void PointCloudViewport::zoom(double factor) {
  impl_->renderer->GetActiveCamera()->Dolly(factor);
  impl_->renderer->ResetCameraClippingRange();
  update();
}

Eigen::Matrix4d PointCloudViewport::worldToClip() const {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  const double aspect = double(std::max(1, width())) / std::max(1, height());
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(aspect, -1, 1);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m->GetElement(r, c);
  return M;
}

QPointF PointCloudViewport::project(const Eigen::Vector3f& point) const {
  const Eigen::Matrix4d M = worldToClip();
  const Eigen::Vector4d clip = M * Eigen::Vector4d(point.x(), point.y(), point.z(), 1.0);
  if (clip.w() <= 0) return {-1e9, -1e9};
  const double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
  return {(nx + 1.0) * 0.5 * width(), (1.0 - ny) * 0.5 * height()};
}

std::optional<PickResult> PointCloudViewport::pick(const QPoint& widget_pos,
                                                   double tolerance_px) const {
  const auto& cloud = impl_->cloud;
  const Eigen::Matrix4d M = worldToClip();
  // Among points within tolerance on screen, the one nearest the camera wins.
  int64_t best = -1;
  double best_depth = 1e300, best_distance = 0.0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    const Eigen::Vector4d clip = M * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    if (clip.w() <= 0) continue;
    const double sx = (clip.x() / clip.w() + 1.0) * 0.5 * width();
    const double sy = (1.0 - clip.y() / clip.w()) * 0.5 * height();
    const double distance = std::hypot(sx - widget_pos.x(), sy - widget_pos.y());
    const double depth = clip.z() / clip.w();
    if (distance <= tolerance_px && depth < best_depth) {
      best = int64_t(i), best_depth = depth, best_distance = distance;
    }
  }
  if (best < 0) return std::nullopt;
  PickResult result;
  result.index = best;
  result.position = cloud.points[size_t(best)];
  if (cloud.hasIntensity()) result.intensity = cloud.intensity[size_t(best)];
  if (cloud.hasRgb()) result.rgb = cloud.rgb[size_t(best)];
  if (cloud.hasSession()) result.session_id = cloud.session_id[size_t(best)];
  if (cloud.hasTime()) result.time_s = cloud.time_s[size_t(best)];
  for (const auto& [name, values] : impl_->scalars) result.scalars[name] = values[size_t(best)];
  result.screen_distance_px = best_distance;
  return result;
}

double PointCloudViewport::lastFrameMs() const {
  return impl_->last_frame_ms;
}

void PointCloudViewport::initializeGL() {
  auto& d = *impl_;
  d.window = Ptr<vtkGenericOpenGLRenderWindow>::New();
  // VTK asks the host to make its context current: use the QOpenGLContext directly, not
  // QOpenGLWidget::makeCurrent(), which would rebind Qt's framebuffer mid-render.
  auto make_current = Ptr<vtkCallbackCommand>::New();
  make_current->SetClientData(this);
  make_current->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    auto* self = static_cast<PointCloudViewport*>(client);
    if (auto* ctx = self->context()) ctx->makeCurrent(ctx->surface());
  });
  auto is_current = Ptr<vtkCallbackCommand>::New();
  is_current->SetClientData(this);
  is_current->SetCallback([](vtkObject*, unsigned long, void* client, void* call_data) {
    auto* self = static_cast<PointCloudViewport*>(client);
    *static_cast<bool*>(call_data) =
        self->context() && QOpenGLContext::currentContext() == self->context();
  });
  d.window->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current);
  d.window->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current);
  d.window->SetFrameBlitModeToBlitToCurrent();
  d.window->AddRenderer(d.renderer);
  d.window->SetReadyForRendering(false);
  d.window->InitializeFromCurrentContext();
}

void PointCloudViewport::resizeGL(int w, int h) {
  if (!impl_->window) return;
  const qreal ratio = devicePixelRatioF();
  impl_->window->SetSize(int(w * ratio), int(h * ratio));
}

void PointCloudViewport::paintGL() {
  auto& d = *impl_;
  if (!d.window) return;
  QElapsedTimer timer;
  timer.start();
  const qreal ratio = devicePixelRatioF();
  d.window->SetSize(int(width() * ratio), int(height() * ratio));
  // Qt changed GL state behind VTK's back: forget VTK's cached state before rendering.
  d.window->GetState()->Reset();
  d.window->GetState()->Push();
  d.window->SetReadyForRendering(true);
  d.window->Render();
  d.window->SetReadyForRendering(false);
  d.window->GetState()->Pop();
  d.last_frame_ms = double(timer.nsecsElapsed()) / 1e6;
  Q_EMIT frameRendered(d.last_frame_ms);
}

void PointCloudViewport::mousePressEvent(QMouseEvent* event) {
  impl_->last_mouse = impl_->press_pos = event->position().toPoint();
  impl_->drag_button = event->button();
  setInteracting(true);
}

void PointCloudViewport::mouseMoveEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  const QPoint delta = pos - impl_->last_mouse;
  impl_->last_mouse = pos;
  if (impl_->drag_button == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier))
    orbit(-delta.x() * 0.4, delta.y() * 0.4);
  else if (impl_->drag_button != Qt::NoButton)
    pan(delta.x(), delta.y());
}

void PointCloudViewport::mouseReleaseEvent(QMouseEvent* event) {
  const bool was_click = (event->position().toPoint() - impl_->press_pos).manhattanLength() < 3;
  impl_->drag_button = Qt::NoButton;
  setInteracting(false);
  if (was_click && event->button() == Qt::LeftButton) {
    Q_EMIT clicked(event->position().toPoint());
    if (auto result = pick(event->position().toPoint())) Q_EMIT pointPicked(*result);
  }
}

void PointCloudViewport::mouseDoubleClickEvent(QMouseEvent*) {
  fitAll();
}

void PointCloudViewport::wheelEvent(QWheelEvent* event) {
  zoom(std::pow(1.1, event->angleDelta().y() / 120.0));
}

void setDefaultSurfaceFormatForVtk() {
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  format.setAlphaBufferSize(0);
  QSurfaceFormat::setDefaultFormat(format);
}

QString vtkVersionString() {
  return QString::fromLatin1(vtkVersion::GetVTKVersion());
}

}  // namespace widgets
}  // namespace umf
