// The simulated world (~500 lines): terrain, water, roads, buildings, trees, cars and poles,
// and the ray caster that hits them. Each object kind's placement and its ray test sit side
// by side because they change together when a kind is added.
#include "sim/scene.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace umf::sim {
namespace {

constexpr uint8_t kBuilding = 0, kTree = 1, kPole = 2;

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// Oriented box (optionally with a gable roof) as a convex solid of outward half-spaces.
Scene::ConvexSolid makeBlock(const Eigen::Vector2d& center, double yaw, double half_x,
                             double half_y, double base_z, double eave_z, double ridge_z,
                             Material side, Material top) {
  Scene::ConvexSolid solid;
  const Eigen::Vector2d ux(std::cos(yaw), std::sin(yaw)), uy(-std::sin(yaw), std::cos(yaw));
  auto add = [&](const Eigen::Vector3d& n, const Eigen::Vector3d& p, Material m) {
    solid.planes.push_back({n.normalized(), n.normalized().dot(p), m});
  };
  const Eigen::Vector3d c(center.x(), center.y(), base_z);
  const Eigen::Vector3d ex(ux.x(), ux.y(), 0), ey(uy.x(), uy.y(), 0);
  add(ex, c + half_x * ex, side);
  add(-ex, c - half_x * ex, side);
  add(ey, c + half_y * ey, side);
  add(-ey, c - half_y * ey, side);
  add({0, 0, -1}, c, side);
  if (ridge_z > eave_z + 1e-3) {
    // Ridge along the local x axis: two planes through the eaves and the ridge line.
    const double rise = ridge_z - eave_z;
    const Eigen::Vector3d n1 = Eigen::Vector3d(ey * rise) + Eigen::Vector3d(0, 0, half_y);
    const Eigen::Vector3d n2 = Eigen::Vector3d(-ey * rise) + Eigen::Vector3d(0, 0, half_y);
    const Eigen::Vector3d ridge(center.x(), center.y(), ridge_z);
    add(n1, ridge, top);
    add(n2, ridge, top);
  } else {
    add({0, 0, 1}, Eigen::Vector3d(center.x(), center.y(), eave_z), top);
  }
  const double r = std::hypot(half_x, half_y);
  solid.min_xy = center - Eigen::Vector2d(r, r);
  solid.max_xy = center + Eigen::Vector2d(r, r);
  solid.top_z = std::max(eave_z, ridge_z);
  return solid;
}

float materialIntensity(Material m) {
  switch (m) {
    case Material::Ground:
      return 45.f;
    case Material::Road:
      return 18.f;
    case Material::Roof:
      return 70.f;
    case Material::Wall:
      return 55.f;
    case Material::Vegetation:
      return 32.f;
    case Material::Car:
      return 110.f;
    case Material::Pole:
      return 90.f;
  }
  return 40.f;
}

uint32_t materialColor(Material m) {
  switch (m) {
    case Material::Ground:
      return 0x9a8a6a;
    case Material::Road:
      return 0x505055;
    case Material::Roof:
      return 0xb04a3a;
    case Material::Wall:
      return 0xd8d0c0;
    case Material::Vegetation:
      return 0x3c7a32;
    case Material::Car:
      return 0x2050c0;
    case Material::Pole:
      return 0xa0a0a0;
  }
  return 0x808080;
}

// Ray against a vertical cylinder (x-y circle, z in [z0, z1]); entry distance.
std::optional<double> intersectCylinder(const Eigen::Vector2d& c, double radius, double z0,
                                        double z1, const Eigen::Vector3d& o,
                                        const Eigen::Vector3d& d, double t_max) {
  const Eigen::Vector2d oc(o.x() - c.x(), o.y() - c.y()), dd(d.x(), d.y());
  const double a = dd.squaredNorm();
  if (a < 1e-12) return std::nullopt;
  const double b = oc.dot(dd), cc = oc.squaredNorm() - radius * radius;
  const double disc = b * b - a * cc;
  if (disc < 0) return std::nullopt;
  const double t = (-b - std::sqrt(disc)) / a;
  if (t <= 0 || t > t_max) return std::nullopt;
  const double z = o.z() + t * d.z();
  if (z < z0 || z > z1) return std::nullopt;
  return t;
}

// Ray against an axis-aligned ellipsoid; the [t_in, t_out] chord if any.
std::optional<std::pair<double, double>> intersectEllipsoid(const Eigen::Vector3d& center,
                                                            const Eigen::Vector3d& radii,
                                                            const Eigen::Vector3d& o,
                                                            const Eigen::Vector3d& d) {
  const Eigen::Vector3d os = (o - center).cwiseQuotient(radii), ds = d.cwiseQuotient(radii);
  const double a = ds.squaredNorm(), b = os.dot(ds), c = os.squaredNorm() - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0) return std::nullopt;
  const double s = std::sqrt(disc);
  return std::make_pair((-b - s) / a, (-b + s) / a);
}

}  // namespace

std::optional<std::pair<double, const Scene::Plane*>> intersectSolid(
    const Scene::ConvexSolid& solid, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
    double t_max) {
  double t_enter = 0.0, t_exit = t_max;
  const Scene::Plane* entry = nullptr;
  for (const auto& plane : solid.planes) {
    const double denom = plane.normal.dot(d);
    const double dist = plane.offset - plane.normal.dot(o);  // >= 0 inside
    if (std::abs(denom) < 1e-12) {
      if (dist < 0) return std::nullopt;
      continue;
    }
    const double t = dist / denom;
    if (denom < 0) {  // entering this half-space
      if (t > t_enter) t_enter = t, entry = &plane;
    } else if (t < t_exit) {
      t_exit = t;
    }
    if (t_enter > t_exit) return std::nullopt;
  }
  if (!entry || t_enter <= 0) return std::nullopt;
  return std::make_pair(t_enter, entry);
}

Scene Scene::generate(const SceneConfig& config) {
  Scene scene;
  scene.config_ = config;
  std::mt19937 rng(config.seed);
  scene.buildTerrain(rng);
  scene.placeRoads(rng);
  scene.placeBuildings(rng);
  scene.placeTrees(rng);
  scene.placeCarsAndPoles(rng);
  scene.buildBuckets();
  return scene;
}

void Scene::buildTerrain(std::mt19937& rng) {
  const double h = config_.half_extent_m + 200.0;  // margin for oblique rays past the edge
  grid_n_ = int(std::ceil(2 * h / cell_m_)) + 1;
  heights_.assign(size_t(grid_n_) * grid_n_, 0.f);
  // Fractal value noise: octaves of bilinearly interpolated random lattices.
  double wavelength = config_.relief_wavelength_m, amplitude = 1.0, total = 0.0;
  std::vector<double> sum(heights_.size(), 0.0);
  for (int octave = 0; octave < 6 && wavelength > 3 * cell_m_; ++octave) {
    const int lattice_n = int(std::ceil(2 * h / wavelength)) + 2;
    std::vector<double> lattice(size_t(lattice_n) * lattice_n);
    for (auto& v : lattice) v = uniform(rng, -1.0, 1.0);
    for (int j = 0; j < grid_n_; ++j)
      for (int i = 0; i < grid_n_; ++i) {
        const double u = i * cell_m_ / wavelength, v = j * cell_m_ / wavelength;
        const int iu = int(u), iv = int(v);
        const double fu = u - iu, fv = v - iv;
        const double su = fu * fu * (3 - 2 * fu), sv = fv * fv * (3 - 2 * fv);
        auto at = [&](int a, int b) { return lattice[size_t(b) * lattice_n + a]; };
        const double value = (1 - sv) * ((1 - su) * at(iu, iv) + su * at(iu + 1, iv)) +
                             sv * ((1 - su) * at(iu, iv + 1) + su * at(iu + 1, iv + 1));
        sum[size_t(j) * grid_n_ + i] += amplitude * value;
      }
    total += amplitude;
    amplitude *= config_.roughness;
    wavelength *= 0.5;
  }
  double lo = 1e300, hi = -1e300;
  for (double v : sum) lo = std::min(lo, v), hi = std::max(hi, v);
  const double scale = hi > lo ? config_.relief_m / (hi - lo) : 0.0;
  for (size_t k = 0; k < sum.size(); ++k) heights_[k] = float((sum[k] - lo) * scale);
  // River: a meandering centre line; the bed is carved a few metres down.
  if (config_.river_width_m > 0) {
    const double phase = uniform(rng, 0, 2 * M_PI), offset = uniform(rng, -0.3, 0.3) * h;
    for (double y = -h; y <= h; y += 5.0)
      river_.emplace_back(offset + 0.15 * h * std::sin(y / (0.4 * h) + phase), y);
  }
  min_ground_ = *std::min_element(heights_.begin(), heights_.end());
  max_ground_ = *std::max_element(heights_.begin(), heights_.end());
  max_slope_ = 0.0;
  for (int j = 0; j + 1 < grid_n_; ++j)
    for (int i = 0; i + 1 < grid_n_; ++i) {
      const size_t k = size_t(j) * grid_n_ + i;
      max_slope_ = std::max({max_slope_, std::abs(double(heights_[k + 1] - heights_[k])) / cell_m_,
                             std::abs(double(heights_[k + grid_n_] - heights_[k])) / cell_m_});
    }
  max_slope_ = max_slope_ * 1.5 + 0.05;  // bilinear cells can be steeper along diagonals
}

double Scene::terrainRaw(double x, double y) const {
  const double h = (grid_n_ - 1) * cell_m_ / 2.0;
  const double u = std::clamp((x + h) / cell_m_, 0.0, grid_n_ - 1.001);
  const double v = std::clamp((y + h) / cell_m_, 0.0, grid_n_ - 1.001);
  const int i = int(u), j = int(v);
  const double fu = u - i, fv = v - j;
  auto at = [&](int a, int b) { return double(heights_[size_t(b) * grid_n_ + a]); };
  return (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i + 1, j)) +
         fv * ((1 - fu) * at(i, j + 1) + fu * at(i + 1, j + 1));
}

double Scene::groundHeight(double x, double y) const {
  return terrainRaw(x, y);
}

bool Scene::isWater(double x, double y) const {
  if (config_.island_radius_m > 0 && std::hypot(x, y) > config_.island_radius_m) return true;
  if (config_.river_width_m > 0 && !river_.empty()) {
    const double step = river_[1].y() - river_[0].y();
    const int k = std::clamp(int((y - river_[0].y()) / step), 0, int(river_.size()) - 1);
    if (std::abs(x - river_[size_t(k)].x()) < config_.river_width_m / 2) return true;
  }
  return false;
}

bool Scene::onRoad(double x, double y) const {
  const Eigen::Vector2d p(x, y);
  for (const auto& road : roads_) {
    const Eigen::Vector2d ab = road.b - road.a;
    const double s = std::clamp((p - road.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((road.a + s * ab - p).norm() < road.half_width_m) return true;
  }
  return false;
}

void Scene::placeRoads(std::mt19937& rng) {
  const double h = config_.half_extent_m;
  for (int k = 0; k < config_.roads; ++k) {
    const double angle = uniform(rng, 0, M_PI);
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d mid(uniform(rng, -0.6, 0.6) * h, uniform(rng, -0.6, 0.6) * h);
    roads_.push_back({mid - 1.6 * h * dir, mid + 1.6 * h * dir, uniform(rng, 3.0, 6.0)});
  }
}

void Scene::placeBuildings(std::mt19937& rng) {
  const double h = config_.half_extent_m;
  std::vector<std::pair<Eigen::Vector2d, double>> placed;  // centre, radius
  for (int attempt = 0;
       attempt < config_.buildings * 30 && int(buildings_.size()) < config_.buildings; ++attempt) {
    const Eigen::Vector2d c(uniform(rng, -h, h), uniform(rng, -h, h));
    const double sx = uniform(rng, config_.building_min_m, config_.building_max_m) / 2;
    const double sy = uniform(rng, config_.building_min_m, config_.building_max_m) / 2;
    const double r = std::hypot(sx, sy);
    if (isWater(c.x(), c.y()) || onRoad(c.x(), c.y())) continue;
    bool clear = true;
    for (const auto& [pc, pr] : placed) clear = clear && (pc - c).norm() > pr + r + 4.0;
    for (const auto& road : roads_) {
      const Eigen::Vector2d ab = road.b - road.a;
      const double s = std::clamp((c - road.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      clear = clear && (road.a + s * ab - c).norm() > r + road.half_width_m + 2.0;
    }
    if (!clear) continue;
    const double yaw = uniform(rng, 0, M_PI);
    double base = 1e300;
    for (double dx : {-sx, sx})
      for (double dy : {-sy, sy}) base = std::min(base, groundHeight(c.x() + dx, c.y() + dy));
    base -= 0.5;
    const double eave =
        base + uniform(rng, config_.building_height_min_m, config_.building_height_max_m);
    const bool gable = uniform(rng, 0, 1) < config_.gable_fraction;
    const double ridge = gable ? eave + uniform(rng, 2.0, 5.0) : eave;
    buildings_.push_back(
        makeBlock(c, yaw, sx, sy, base, eave, ridge, Material::Wall, Material::Roof));
    placed.emplace_back(c, r);
    // Roof clutter on flat roofs: air-conditioning units, stair houses.
    if (!gable) {
      const int units = std::uniform_int_distribution<int>(1, 4)(rng);
      for (int u = 0; u < units; ++u) {
        const Eigen::Vector2d local(uniform(rng, -0.6, 0.6) * sx, uniform(rng, -0.6, 0.6) * sy);
        const Eigen::Vector2d uc = c + Eigen::Rotation2Dd(yaw) * local;
        const double s = uniform(rng, 0.8, 2.5);
        buildings_.push_back(makeBlock(uc, yaw, s, s * uniform(rng, 0.6, 1.4), eave - 0.1,
                                       eave + uniform(rng, 1.0, 3.0), 0.0, Material::Wall,
                                       Material::Roof));
      }
    }
  }
}

void Scene::placeTrees(std::mt19937& rng) {
  const double h = config_.half_extent_m;
  const int clusters = std::max(1, config_.trees / 25);
  std::vector<Eigen::Vector2d> centres;
  for (int k = 0; k < clusters; ++k) centres.emplace_back(uniform(rng, -h, h), uniform(rng, -h, h));
  std::normal_distribution<double> spread(0.0, config_.tree_cluster_m / 2);
  for (int attempt = 0; attempt < config_.trees * 10 && int(trees_.size()) < config_.trees;
       ++attempt) {
    const auto& c = centres[size_t(attempt) % centres.size()];
    const Eigen::Vector2d p(c.x() + spread(rng), c.y() + spread(rng));
    if (std::abs(p.x()) > h + 50 || std::abs(p.y()) > h + 50) continue;
    if (isWater(p.x(), p.y()) || onRoad(p.x(), p.y())) continue;
    bool clear = true;
    for (const auto& b : buildings_)
      clear = clear && !(p.x() > b.min_xy.x() - 2 && p.x() < b.max_xy.x() + 2 &&
                         p.y() > b.min_xy.y() - 2 && p.y() < b.max_xy.y() + 2);
    if (!clear) continue;
    Tree tree;
    tree.base_z = groundHeight(p.x(), p.y());
    tree.crown_radius_m = uniform(rng, 2.0, 5.0);
    tree.crown_half_height_m = tree.crown_radius_m * uniform(rng, 0.9, 1.6);
    const double trunk = uniform(rng, 2.0, 6.0);
    tree.crown_center = {p.x(), p.y(), tree.base_z + trunk + tree.crown_half_height_m};
    tree.attenuation_per_m = uniform(rng, 0.25, 0.8);
    tree.trunk_radius_m = uniform(rng, 0.15, 0.35);
    trees_.push_back(tree);
  }
}

void Scene::placeCarsAndPoles(std::mt19937& rng) {
  if (roads_.empty()) return;
  const double h = config_.half_extent_m;
  for (int k = 0; k < config_.cars; ++k) {
    const auto& road = roads_[size_t(k) % roads_.size()];
    const Eigen::Vector2d ab = road.b - road.a, dir = ab.normalized(), side(-dir.y(), dir.x());
    const Eigen::Vector2d c =
        road.a + uniform(rng, 0.2, 0.8) * ab + side * uniform(rng, -0.5, 0.5) * road.half_width_m;
    if (std::abs(c.x()) > h || std::abs(c.y()) > h || isWater(c.x(), c.y())) continue;
    const double base = groundHeight(c.x(), c.y());
    buildings_.push_back(makeBlock(c, std::atan2(dir.y(), dir.x()), 2.3, 0.9, base - 0.2,
                                   base + uniform(rng, 1.4, 1.9), 0.0, Material::Car,
                                   Material::Car));
  }
  for (int k = 0; k < config_.poles; ++k) {
    const auto& road = roads_[size_t(k) % roads_.size()];
    const Eigen::Vector2d ab = road.b - road.a, dir = ab.normalized(), side(-dir.y(), dir.x());
    const Eigen::Vector2d c = road.a + uniform(rng, 0.15, 0.85) * ab +
                              side * (road.half_width_m + 1.0) * (k % 2 ? 1 : -1);
    if (std::abs(c.x()) > h || std::abs(c.y()) > h || isWater(c.x(), c.y())) continue;
    poles_.push_back({c, groundHeight(c.x(), c.y()), uniform(rng, 6.0, 12.0), 0.15});
  }
}

void Scene::addBucket(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, uint8_t kind,
                      uint32_t index) {
  const double h = bucket_n_ * bucket_m_ / 2.0;
  const int i0 = std::clamp(int((lo.x() + h) / bucket_m_), 0, bucket_n_ - 1);
  const int i1 = std::clamp(int((hi.x() + h) / bucket_m_), 0, bucket_n_ - 1);
  const int j0 = std::clamp(int((lo.y() + h) / bucket_m_), 0, bucket_n_ - 1);
  const int j1 = std::clamp(int((hi.y() + h) / bucket_m_), 0, bucket_n_ - 1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) buckets_[size_t(j) * bucket_n_ + i].emplace_back(kind, index);
}

void Scene::buildBuckets() {
  bucket_n_ = int(std::ceil(2 * (config_.half_extent_m + 200.0) / bucket_m_));
  buckets_.assign(size_t(bucket_n_) * bucket_n_, {});
  max_object_z_ = max_ground_;
  for (uint32_t k = 0; k < buildings_.size(); ++k) {
    addBucket(buildings_[k].min_xy, buildings_[k].max_xy, kBuilding, k);
    max_object_z_ = std::max(max_object_z_, buildings_[k].top_z);
  }
  for (uint32_t k = 0; k < trees_.size(); ++k) {
    const auto& t = trees_[k];
    const Eigen::Vector2d c = t.crown_center.head<2>();
    const Eigen::Vector2d r(t.crown_radius_m, t.crown_radius_m);
    addBucket(c - r, c + r, kTree, k);
    max_object_z_ = std::max(max_object_z_, t.crown_center.z() + t.crown_half_height_m);
  }
  for (uint32_t k = 0; k < poles_.size(); ++k) {
    const Eigen::Vector2d r(0.5, 0.5);
    addBucket(poles_[k].xy - r, poles_[k].xy + r, kPole, k);
    max_object_z_ = std::max(max_object_z_, poles_[k].base_z + poles_[k].height_m);
  }
}

std::optional<double> Scene::intersectTerrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                              double t_max) const {
  // Sphere tracing on the height field: with slope bounded by L, a ray point h metres above
  // the ground can advance h / (|d_z| + L·|d_xy|) without crossing it.
  if (d.z() >= 0 && o.z() > max_ground_) return std::nullopt;
  double t = 0.0;
  if (o.z() > max_ground_ && d.z() < 0) t = (o.z() - max_ground_) / -d.z();
  const double speed = std::abs(d.z()) + max_slope_ * std::hypot(d.x(), d.y());
  for (int iteration = 0; iteration < 400 && t <= t_max; ++iteration) {
    const Eigen::Vector3d p = o + t * d;
    const double gap = p.z() - groundHeight(p.x(), p.y());
    if (gap < 0.005) return gap < -0.5 ? std::nullopt : std::optional<double>(t);
    if (p.z() < min_ground_ && d.z() < 0) return std::nullopt;
    t += std::max(gap / speed, 0.004);
  }
  return std::nullopt;
}

std::optional<Hit> Scene::castRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                  double max_range_m, std::mt19937& rng) const {
  double best_t = max_range_m;
  Material best_material = Material::Ground;
  Eigen::Vector3d best_normal(0, 0, 1);
  bool hit = false;
  if (auto t = intersectTerrain(o, d, max_range_m)) {
    const Eigen::Vector3d p = o + *t * d;
    best_t = *t;
    hit = !isWater(p.x(), p.y());
    best_material = onRoad(p.x(), p.y()) ? Material::Road : Material::Ground;
    if (!hit) best_t = *t;  // water: nothing behind it is seen either
  }
  // Objects: walk the buckets along the horizontal track of the ray inside the object slab.
  double t0 = 0.0, t1 = best_t;
  if (d.z() < 0) t0 = std::max(0.0, (o.z() - max_object_z_) / -d.z());
  if (t0 < t1) {
    const double h = bucket_n_ * bucket_m_ / 2.0;
    const double length = (t1 - t0) * std::hypot(d.x(), d.y());
    const int steps = int(length / (bucket_m_ * 0.5)) + 2;
    int last_cell = -1;
    std::vector<uint64_t> seen;
    for (int s = 0; s <= steps; ++s) {
      const double t = t0 + (t1 - t0) * s / steps;
      const Eigen::Vector3d p = o + t * d;
      const int i = int((p.x() + h) / bucket_m_), j = int((p.y() + h) / bucket_m_);
      if (i < 0 || j < 0 || i >= bucket_n_ || j >= bucket_n_) continue;
      const int cell = j * bucket_n_ + i;
      if (cell == last_cell) continue;
      last_cell = cell;
      for (const auto& [kind, index] : buckets_[size_t(cell)]) {
        const uint64_t key = (uint64_t(kind) << 32) | index;
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
        seen.push_back(key);
        if (kind == kBuilding) {
          if (auto r = intersectSolid(buildings_[index], o, d, best_t); r && r->first < best_t) {
            best_t = r->first, best_material = r->second->material;
            best_normal = r->second->normal, hit = true;
          }
        } else if (kind == kPole) {
          const auto& pole = poles_[index];
          if (auto r = intersectCylinder(pole.xy, pole.radius_m, pole.base_z,
                                         pole.base_z + pole.height_m, o, d, best_t);
              r && *r < best_t) {
            best_t = *r, best_material = Material::Pole, hit = true;
            best_normal = Eigen::Vector3d(-d.x(), -d.y(), 0).normalized();
          }
        } else {
          const auto& tree = trees_[index];
          const Eigen::Vector3d radii(tree.crown_radius_m, tree.crown_radius_m,
                                      tree.crown_half_height_m);
          if (auto chord = intersectEllipsoid(tree.crown_center, radii, o, d)) {
            const double enter = std::max(chord->first, 0.0), leave = chord->second;
            if (leave > enter && enter < best_t) {
              // Beer–Lambert: the return happens at an exponential depth, or not at all.
              const double depth =
                  std::exponential_distribution<double>(tree.attenuation_per_m)(rng);
              if (enter + depth < std::min(leave, best_t)) {
                best_t = enter + depth, best_material = Material::Vegetation, hit = true;
                best_normal = -d;
              }
            }
          }
          const Eigen::Vector2d xy = tree.crown_center.head<2>();
          if (auto r = intersectCylinder(xy, tree.trunk_radius_m, tree.base_z,
                                         tree.crown_center.z(), o, d, best_t);
              r && *r < best_t) {
            best_t = *r, best_material = Material::Pole, hit = true;
            best_normal = Eigen::Vector3d(-d.x(), -d.y(), 0).normalized();
          }
        }
      }
    }
  }
  if (!hit) return std::nullopt;
  Hit result;
  result.range_m = best_t;
  result.point = o + best_t * d;
  result.material = best_material;
  if (best_material == Material::Ground || best_material == Material::Road) {
    // Terrain normal from the height-field gradient.
    const double e = 0.5, x = result.point.x(), y = result.point.y();
    best_normal = Eigen::Vector3d(groundHeight(x - e, y) - groundHeight(x + e, y),
                                  groundHeight(x, y - e) - groundHeight(x, y + e), 2 * e)
                      .normalized();
  }
  const double incidence = std::abs(best_normal.dot(d));
  result.intensity =
      float(std::min(255.0, materialIntensity(best_material) * (0.4 + 0.6 * std::sqrt(incidence))));
  result.rgb = materialColor(best_material);
  return result;
}

}  // namespace umf::sim
