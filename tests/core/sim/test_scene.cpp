#include <QtTest>
#include <random>

#include "sim/presets.h"
#include "sim/scene.h"
#include "sim/scene_sampler.h"

using namespace umf;
using namespace umf::sim;

class TestScene : public QObject {
  Q_OBJECT
  Scene scene_;

 private Q_SLOTS:
  void initTestCase() { scene_ = Scene::generate(preset("small")->scene); }

  void generationIsDeterministic() {
    const Scene again = Scene::generate(preset("small")->scene);
    QCOMPARE(again.groundHeight(12.3, -45.6), scene_.groundHeight(12.3, -45.6));
    QCOMPARE(again.buildingCount(), scene_.buildingCount());
  }

  void terrainSpansTheConfiguredRelief() {
    const double relief = scene_.maxGround() - scene_.minGround();
    QVERIFY2(std::abs(relief - preset("small")->scene.relief_m) < 0.5,
             qPrintable(QString::number(relief)));
  }

  void nadirRayHitsTheGroundOrAnObjectAboveIt() {
    std::mt19937 rng(3);
    int ground_hits = 0;
    for (int k = 0; k < 200; ++k) {
      const double x = -100 + k, y = 37.0;
      const Eigen::Vector3d origin(x, y, 200);
      auto hit = scene_.castRay(origin, {0, 0, -1}, 400, rng);
      if (scene_.isWater(x, y)) {
        QVERIFY(!hit);
        continue;
      }
      QVERIFY(hit);
      const double ground = scene_.groundHeight(x, y);
      QVERIFY2(hit->point.z() >= ground - 0.02, "a return below the ground");
      QCOMPARE(hit->range_m, 200 - hit->point.z());
      if (hit->material == Material::Ground || hit->material == Material::Road) {
        QVERIFY(std::abs(hit->point.z() - ground) < 0.02);
        ++ground_hits;
      }
    }
    QVERIFY(ground_hits > 100);
  }

  void obliqueRayHitsTerrainWhereHeightMatches() {
    std::mt19937 rng(4);
    const Eigen::Vector3d d = Eigen::Vector3d(0.5, 0.2, -1).normalized();
    auto hit = scene_.castRay({-30, -20, 150}, d, 500, rng);
    QVERIFY(hit);
    if (hit->material == Material::Ground)
      QVERIFY(std::abs(hit->point.z() - scene_.groundHeight(hit->point.x(), hit->point.y())) <
              0.02);
  }

  void convexSolidEntryIsItsTop() {
    Scene::ConvexSolid box;
    box.planes = {{{1, 0, 0}, 1, Material::Wall}, {{-1, 0, 0}, 1, Material::Wall},
                  {{0, 1, 0}, 1, Material::Wall}, {{0, -1, 0}, 1, Material::Wall},
                  {{0, 0, 1}, 5, Material::Roof}, {{0, 0, -1}, 0, Material::Wall}};
    auto hit = intersectSolid(box, {0.2, 0.3, 20}, {0, 0, -1}, 100);
    QVERIFY(hit);
    QCOMPARE(hit->first, 15.0);
    QCOMPARE(hit->second->material, Material::Roof);
    QVERIFY(!intersectSolid(box, {3, 0, 20}, {0, 0, -1}, 100));
    auto side = intersectSolid(box, {-10, 0, 2}, {1, 0, 0}, 100);
    QVERIFY(side);
    QCOMPARE(side->first, 9.0);
    QCOMPARE(side->second->material, Material::Wall);
  }

  void samplerProducesAttributedPoints() {
    SamplerConfig config;
    config.spacing_m = 4.0;
    const PointCloud cloud = sampleScene(scene_, config);
    QVERIFY(cloud.size() > 4000);
    QVERIFY(cloud.consistent());
    QVERIFY(cloud.hasIntensity() && cloud.hasRgb());
  }

  void unknownPresetIsAnError() {
    auto p = preset("mars");
    QVERIFY(!p);
    QVERIFY(QString::fromStdString(p.error().message).contains("small"));
  }
};

QTEST_APPLESS_MAIN(TestScene)
#include "test_scene.moc"
