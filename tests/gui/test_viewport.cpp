#include <QtTest>

#include "sim/scene_sampler.h"
#include "support/gui_test.h"
#include "support/screenshot.h"
#include "widgets/point_cloud_viewport.h"

using namespace umf;
using namespace umf::widgets;

namespace {

const QColor kBackground(25, 28, 34);

// Two flat 40 m × 40 m patches side by side: a low one (z = 0, session 1) and a high one
// (z = 10, session 2), 0.25 m apart.
PointCloud twoPatches() {
  PointCloud cloud;
  for (int patch = 0; patch < 2; ++patch)
    for (int i = 0; i < 160; ++i)
      for (int j = 0; j < 160; ++j) {
        cloud.points.emplace_back(-45.f + patch * 50.f + i * 0.25f, -20.f + j * 0.25f,
                                  patch * 10.f);
        cloud.session_id.push_back(uint16_t(patch + 1));
        cloud.intensity.push_back(patch ? 200.f : 10.f);
      }
  return cloud;
}

}  // namespace

class TestViewport : public QObject {
  Q_OBJECT
  std::unique_ptr<PointCloudViewport> view_;

  QImage render(const QString& name) {
    view_->update();
    QTest::qWait(50);
    return test::grabAndSave(view_.get(), name);
  }

 private Q_SLOTS:
  void init() {
    view_ = std::make_unique<PointCloudViewport>();
    view_->resize(640, 480);
    view_->setBackground(kBackground);
    view_->show();
    QVERIFY(QTest::qWaitForWindowExposed(view_.get()));
  }
  void cleanup() { view_.reset(); }

  void demoCloudIsVisibleInHeightAndRgbModes() {
    const PointCloud cloud = sim::demoCloud(100'000);
    QVERIFY(cloud.size() > 80'000);
    view_->setCloud(cloud);
    view_->setView(ViewDirection::Top);
    view_->setColorMode(ColorMode::Height);
    const QImage height = render(QStringLiteral("viewport_demo_height"));
    const int covered = test::countNonBackground(height, kBackground);
    QVERIFY2(covered > height.width() * height.height() / 5,
             qPrintable(QStringLiteral("only %1 cloud pixels").arg(covered)));
    view_->setColorMode(ColorMode::Rgb);
    const QImage rgb = render(QStringLiteral("viewport_demo_rgb"));
    int differing = 0, greenish = 0;
    for (int y = 0; y < rgb.height(); y += 2)
      for (int x = 0; x < rgb.width(); x += 2) {
        const QColor a = rgb.pixelColor(x, y), b = height.pixelColor(x, y);
        if (!test::near(a, b, 30)) ++differing;
        if (a.green() > a.red() + 20 && a.green() > a.blue() + 20) ++greenish;
      }
    QVERIFY2(differing > covered / 8, "RGB mode looks like height mode");
    QVERIFY2(greenish > 100, "no vegetation colour in RGB mode");
  }

  void heightModeMapsLowToBlueAndHighToRed() {
    view_->setCloud(twoPatches());
    view_->setView(ViewDirection::Top);
    view_->setColorMode(ColorMode::Height);
    QCOMPARE(view_->colorRange().first, 0.0);
    QCOMPARE(view_->colorRange().second, 10.0);
    const QImage image = render(QStringLiteral("viewport_height_ramp"));
    const QPointF low = view_->project({-25.f, 0.f, 0.f});
    const QPointF high = view_->project({25.f, 0.f, 10.f});
    const QColor low_color = test::meanColorAround(image, low.toPoint(), 8, kBackground);
    const QColor high_color = test::meanColorAround(image, high.toPoint(), 8, kBackground);
    QVERIFY2(low_color.blue() > 150 && low_color.red() < 60,
             qPrintable(QStringLiteral("low patch %1").arg(low_color.name())));
    QVERIFY2(high_color.red() > 150 && high_color.blue() < 60,
             qPrintable(QStringLiteral("high patch %1").arg(high_color.name())));
  }

  void sessionModeColoursEachSessionDifferently() {
    view_->setCloud(twoPatches());
    view_->setView(ViewDirection::Top);
    view_->setColorMode(ColorMode::Session);
    const QImage image = render(QStringLiteral("viewport_sessions"));
    const QColor one =
        test::meanColorAround(image, view_->project({-25.f, 0.f, 0.f}).toPoint(), 6, kBackground);
    const QColor two =
        test::meanColorAround(image, view_->project({25.f, 0.f, 10.f}).toPoint(), 6, kBackground);
    QVERIFY2(!test::near(one, two, 60), qPrintable(one.name() + " vs " + two.name()));
  }

  void scalarFieldAndIntensityModes() {
    view_->setCloud(twoPatches());
    std::vector<float> residual(view_->pointCount());
    for (size_t i = 0; i < residual.size(); ++i) residual[i] = float(i % 100) / 100.f;
    QVERIFY(view_->setScalarField(QStringLiteral("residual"), residual));
    QVERIFY(!view_->setScalarField(QStringLiteral("bad"), {1.f}));
    view_->setColorMode(ColorMode::Scalar, QStringLiteral("residual"));
    QCOMPARE(view_->colorRange().second, 0.99f);
    view_->setColorMode(ColorMode::Intensity);
    QCOMPARE(view_->colorRange().first, 10.0);
    QCOMPARE(view_->colorRange().second, 200.0);
  }

  // A translated field name (Chinese, Greek) is drawn with a font that has its glyphs: two
  // titles of the same length that differ only in their Chinese characters render differently
  // (with VTK's Latin-only font both would be the same row of empty boxes).
  void colourBarTitlesInOtherScriptsHaveTheirGlyphs() {
    view_->setCloud(twoPatches());
    std::vector<float> values(view_->pointCount(), 0.5f);
    auto title_area = [&](const QString& title, const QString& png) {
      view_->setColorMode(ColorMode::Scalar, title);
      const QImage image = render(png);
      return image.copy(int(image.width() * 0.82), 0, image.width() / 6, int(image.height() * 0.2));
    };
    const QString a = QStringLiteral("RTK 残差 (m)"), b = QStringLiteral("RTK 差残 (m)");
    QVERIFY(view_->setScalarField(a, values));
    QVERIFY(view_->setScalarField(b, values));
    const QImage first = title_area(a, QStringLiteral("viewport_title_zh_a"));
    const QImage second = title_area(b, QStringLiteral("viewport_title_zh_b"));
    QVERIFY(!first.isNull());
    QVERIFY2(first != second, "both Chinese titles rendered alike: no glyphs");
  }

  void markersAreDrawnInTheirColoursOverTheCloud() {
    view_->setCloud(twoPatches());
    view_->setView(ViewDirection::Top);
    view_->setColorMode(ColorMode::Height);
    const Eigen::Vector3f on_low(-30.f, -10.f, 0.5f), on_high(30.f, 5.f, 10.5f);
    view_->setMarkers({{on_low, QColor(255, 255, 0), QStringLiteral("GCP01 +0.012")},
                       {on_high, QColor(0, 255, 0), QStringLiteral("RC01 -0.030")}},
                      16.f);
    QCOMPARE(view_->markerCount(), size_t(2));
    const QImage image = render(QStringLiteral("viewport_markers"));
    const QColor low = image.pixelColor(view_->project(on_low).toPoint());
    const QColor high = image.pixelColor(view_->project(on_high).toPoint());
    // Spheres are shaded: the centre pixel is near the colour, not exactly it.
    QVERIFY2(low.red() > 180 && low.green() > 180 && low.blue() < 90, qPrintable(low.name()));
    QVERIFY2(high.green() > 180 && high.red() < 90 && high.blue() < 90, qPrintable(high.name()));
    view_->setMarkers({});
    QCOMPARE(view_->markerCount(), size_t(0));
    const QImage cleared = render(QStringLiteral("viewport_markers_cleared"));
    const QColor under = cleared.pixelColor(view_->project(on_high).toPoint());
    QVERIFY2(under.red() > 150 && under.green() < 90, qPrintable(under.name()));  // the red patch
  }

  void pickReturnsThePointUnderTheCursor() {
    view_->setCloud(twoPatches());
    view_->setView(ViewDirection::Top);
    render(QStringLiteral("viewport_pick"));
    const size_t target = 160 * 160 + 80 * 160 + 80;  // centre of the high patch
    const QPointF at = view_->project(twoPatches().points[target]);
    auto picked = view_->pick(at.toPoint(), 3.0);
    QVERIFY(picked);
    QVERIFY((picked->position - twoPatches().points[target]).norm() < 1.0f);
    QCOMPARE(picked->session_id, uint16_t(2));
    QCOMPARE(picked->intensity, 200.f);
    QVERIFY(!view_->pick(QPoint(2, 2), 3.0));
  }

  void cameraControlsMoveTheView() {
    view_->setCloud(twoPatches());
    view_->setView(ViewDirection::Top);
    const QPointF before = view_->project({25.f, 0.f, 10.f});
    view_->pan(40, 0);
    const QPointF panned = view_->project({25.f, 0.f, 10.f});
    QVERIFY2(std::abs(panned.x() - before.x() - 40) < 3,
             qPrintable(QString::number(panned.x() - before.x())));
    view_->zoom(2.0);
    const QPointF a = view_->project({-25.f, 0.f, 0.f}), b = view_->project({25.f, 0.f, 10.f});
    view_->zoom(0.5);
    const QPointF c = view_->project({-25.f, 0.f, 0.f}), d = view_->project({25.f, 0.f, 10.f});
    QVERIFY(QLineF(a, b).length() > 1.5 * QLineF(c, d).length());
    view_->setView(ViewDirection::Front);
    const QPointF front_low = view_->project({-25.f, 0.f, 0.f}),
                  front_high = view_->project({25.f, 0.f, 10.f});
    QVERIFY(front_high.y() < front_low.y());  // higher patch is higher on screen
    view_->orbit(90, 0);
    QVERIFY(std::abs(view_->project({25.f, 0.f, 10.f}).x() - front_high.x()) > 20);
  }

  void levelOfDetailKeepsASpatiallyUniformSubset() {
    PointCloud big;
    for (int i = 0; i < 1000; ++i)
      for (int j = 0; j < 1000; ++j)
        big.points.emplace_back(i * 0.1f, j * 0.1f, float((i * j) % 7) * 0.1f);
    view_->setInteractivePointBudget(100'000);
    view_->setCloud(big);
    QVERIFY(view_->lodPointCount() <= 100'000);
    QVERIFY(view_->lodPointCount() > 40'000);
    view_->setInteracting(true);
    const QImage moving = render(QStringLiteral("viewport_lod_moving"));
    view_->setInteracting(false);
    const QImage still = render(QStringLiteral("viewport_lod_still"));
    // The subset still covers the whole square: coverage within 30 % of the full cloud's.
    const int a = test::countNonBackground(moving, kBackground),
              b = test::countNonBackground(still, kBackground);
    QVERIFY2(a > 0.7 * b, qPrintable(QStringLiteral("%1 vs %2").arg(a).arg(b)));
  }

  void eyeDomeLightingRenders() {
    view_->setCloud(sim::demoCloud(50'000));
    view_->setView(ViewDirection::Iso);
    view_->setEyeDomeLighting(true);
    QVERIFY(view_->eyeDomeLighting());
    const QImage image = render(QStringLiteral("viewport_edl"));
    QVERIFY(test::countNonBackground(image, kBackground) > 5000);
  }
};

UMF_GUI_TEST_MAIN(TestViewport)
#include "test_viewport.moc"
