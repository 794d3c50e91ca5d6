#include "pcdist/lidar/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_random.hpp"

namespace pcdist::lidar {

std::string_view to_string(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::road: return "road";
    case SurfaceKind::kerb: return "kerb";
    case SurfaceKind::sidewalk: return "sidewalk";
    case SurfaceKind::building: return "building";
    case SurfaceKind::vegetation: return "vegetation";
    case SurfaceKind::car: return "car";
    case SurfaceKind::pole: return "pole";
    case SurfaceKind::trunk: return "trunk";
    case SurfaceKind::crown: return "crown";
    case SurfaceKind::pedestrian: return "pedestrian";
  }
  return "?";
}

Shape Shape::box(SurfaceKind kind, const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw,
                 float reflectance) {
  return Shape{Type::box, kind, center, half, yaw, reflectance};
}
Shape Shape::cylinder(SurfaceKind kind, double x, double y, double radius, double z0, double z1, float reflectance) {
  return Shape{Type::cylinder, kind, Eigen::Vector3d(x, y, 0.5 * (z0 + z1)), Eigen::Vector3d(radius, z0, z1), 0.0,
               reflectance};
}
Shape Shape::ellipsoid(SurfaceKind kind, const Eigen::Vector3d& center, const Eigen::Vector3d& radii,
                       float reflectance) {
  return Shape{Type::ellipsoid, kind, center, radii, 0.0, reflectance};
}

Eigen::Vector3d Shape::bounding_circle() const {
  switch (type) {
    case Type::box: return {center.x(), center.y(), std::hypot(size.x(), size.y())};
    case Type::cylinder: return {center.x(), center.y(), size.x()};
    case Type::ellipsoid: return {center.x(), center.y(), std::max(size.x(), size.y())};
  }
  return {center.x(), center.y(), 0.0};
}

std::optional<RayHit> Shape::intersect(const Ray& ray, double t_min, double t_max) const {
  switch (type) {
    case Type::box: return intersect_box(ray, center, size, yaw, t_min, t_max);
    case Type::cylinder:
      return intersect_cylinder(ray, Eigen::Vector2d(center.x(), center.y()), size.x(), size.y(), size.z(), t_min,
                                t_max);
    case Type::ellipsoid: return intersect_ellipsoid(ray, center, size, t_min, t_max);
  }
  return std::nullopt;
}

std::optional<SceneHit> Scene::cast_ground(const Ray& ray, double t_min, double t_max) const {
  const Ground& g = ground;
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  std::optional<SceneHit> best;
  const auto offer = [&](const std::optional<RayHit>& h, float refl, SurfaceKind kind) {
    if (h && (!best || h->t < best->t)) best = SceneHit{h->t, h->normal, refl, kind, -1};
  };
  const double yc = g.road_center_y, w = g.road_half_width, s = g.camber;
  // road halves: z = -s (y - yc) (left, y >= yc) and z = s (y - yc) (right)
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d n(0.0, side * s, 1.0);  // n.p = s*side*y + z = s*side*yc
    const auto h = intersect_plane(ray, n, side * s * yc, t_min, t_max);
    if (h) {
      const double dy = (o.y() + h->t * d.y() - yc) * side;
      if (dy >= 0 && dy < w) offer(h, g.road_reflectance, SurfaceKind::road);
    }
  }
  if (w < 1e5) {
    const auto h = intersect_plane(ray, Eigen::Vector3d::UnitZ(), g.kerb_height, t_min, t_max);
    if (h && std::abs(o.y() + h->t * d.y() - yc) >= w) offer(h, g.sidewalk_reflectance, SurfaceKind::sidewalk);
    for (const double side : {1.0, -1.0}) {
      const auto f = intersect_plane(ray, Eigen::Vector3d::UnitY(), yc + side * w, t_min, t_max);
      if (f) {
        const double z = o.z() + f->t * d.z();
        if (z >= -s * w && z <= g.kerb_height) offer(f, g.kerb_reflectance, SurfaceKind::kerb);
      }
    }
  }
  return best;
}

std::optional<SceneHit> Scene::cast(const Ray& ray, double t_min, double t_max, std::span<const int> candidates) const {
  std::optional<SceneHit> best = cast_ground(ray, t_min, t_max);
  double limit = best ? best->t : t_max;
  for (const int i : candidates) {
    const Shape& sh = shapes[static_cast<std::size_t>(i)];
    if (const auto h = sh.intersect(ray, t_min, limit)) {
      best = SceneHit{h->t, h->normal, sh.reflectance, sh.kind, i};
      limit = h->t;
    }
  }
  return best;
}

std::optional<SceneHit> Scene::cast(const Ray& ray, double t_min, double t_max) const {
  std::vector<int> all(shapes.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return cast(ray, t_min, t_max, all);
}

Scene flat_scene() { return Scene{}; }

namespace {

using detail::SimRng;
using V3 = Eigen::Vector3d;

float refl(SimRng& rng, double lo, double hi) { return static_cast<float>(rng.uniform(lo, hi)); }

/// A car: body box and a narrower, shorter cabin box on top.
void add_car(std::vector<Shape>& out, SimRng& rng, double x, double y, double yaw) {
  const double len = rng.uniform(3.9, 4.9), wid = rng.uniform(1.7, 1.95), body_top = rng.uniform(0.9, 1.05);
  const double cabin_top = body_top + rng.uniform(0.45, 0.6);
  const float r = refl(rng, 0.05, 0.6);  // dark to bright paint
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  out.push_back(Shape::box(SurfaceKind::car, V3(x, y, 0.5 * (0.3 + body_top)), V3(len / 2, wid / 2, 0.5 * (body_top - 0.3)),
                           yaw, r));
  const double shift = rng.uniform(-0.4, 0.0);  // cabin a little towards the rear
  out.push_back(Shape::box(SurfaceKind::car, V3(x + cs * shift, y + sn * shift, 0.5 * (body_top + cabin_top)),
                           V3(len * 0.3, wid / 2 - 0.12, 0.5 * (cabin_top - body_top)), yaw, r * 0.7f));
  // wheels: four short cylinders so rays under the body stop at the wheels
  for (const double fx : {-0.33, 0.33})
    for (const double fy : {-0.5, 0.5}) {
      const double lx = fx * len, ly = fy * (wid - 0.3);
      out.push_back(Shape::cylinder(SurfaceKind::car, x + cs * lx - sn * ly, y + sn * lx + cs * ly, 0.32, 0.0, 0.6, 0.08f));
    }
}

void add_tree(std::vector<Shape>& out, SimRng& rng, double x, double y, double ground_z) {
  const double trunk_h = rng.uniform(1.8, 3.2), trunk_r = rng.uniform(0.1, 0.25);
  out.push_back(Shape::cylinder(SurfaceKind::trunk, x, y, trunk_r, ground_z, ground_z + trunk_h + 0.5, refl(rng, 0.2, 0.35)));
  const double rxy = rng.uniform(1.3, 3.0), rz = rng.uniform(1.2, 2.6);
  out.push_back(Shape::ellipsoid(SurfaceKind::crown, V3(x, y, ground_z + trunk_h + 0.8 * rz), V3(rxy, rxy * rng.uniform(0.85, 1.15), rz),
                                 refl(rng, 0.25, 0.45)));
}

void add_pedestrian(std::vector<Shape>& out, SimRng& rng, double x, double y, double ground_z) {
  const double h = rng.uniform(1.55, 1.9), r = rng.uniform(0.18, 0.26);
  out.push_back(Shape::cylinder(SurfaceKind::pedestrian, x, y, r, ground_z, ground_z + h - 0.25, refl(rng, 0.1, 0.5)));
  out.push_back(Shape::ellipsoid(SurfaceKind::pedestrian, V3(x, y, ground_z + h - 0.12), V3(0.1, 0.1, 0.13), 0.3f));
}

}  // namespace

Scene make_street(std::uint64_t seed, const StreetOptions& opt) {
  SimRng rng(seed);
  Scene scene;
  Ground& g = scene.ground;
  g.road_half_width = rng.uniform(4.5, 7.0);
  g.road_center_y = g.road_half_width - rng.uniform(3.0, 3.6);  // the sensor drives in the right lane
  g.camber = rng.uniform(0.01, 0.025);
  g.kerb_height = rng.uniform(0.1, 0.16);
  g.road_reflectance = refl(rng, 0.18, 0.28);
  g.sidewalk_reflectance = refl(rng, 0.22, 0.35);
  scene.sensor_yaw_rad = rng.uniform(-0.03, 0.03);
  const double density = std::max(0.0, opt.object_density);
  const double x_lo = -opt.behind_m, x_hi = opt.ahead_m;
  const double kz = g.kerb_height;
  auto& out = scene.shapes;

  // one possible cross street (both sides open) ahead
  const bool cross = rng.chance(0.45);
  const double cross_x = rng.uniform(15.0, 60.0), cross_w = rng.uniform(10.0, 18.0);

  for (const double side : {1.0, -1.0}) {
    const double kerb_y = g.road_center_y + side * g.road_half_width;
    const double walk = rng.uniform(1.8, 4.0);
    const double facade_base = kerb_y + side * walk;  // facade line before setbacks
    // facades: segments with gaps, setbacks and recesses
    double x = x_lo;
    while (x < x_hi) {
      const bool in_cross = cross && x + 1 > cross_x - cross_w / 2 && x < cross_x + cross_w / 2;
      if (in_cross) {
        x = cross_x + cross_w / 2;
        continue;
      }
      if (rng.chance(0.3)) {  // gap: yard, drive, parking; sometimes a hedge or fence set back
        const double len = rng.uniform(3.0, 14.0);
        if (rng.chance(0.5)) {
          const double hy = facade_base + side * rng.uniform(0.0, 2.0);
          const double hh = rng.uniform(0.8, 2.0);
          out.push_back(Shape::box(SurfaceKind::vegetation, V3(x + len / 2, hy + side * 0.4, kz + hh / 2),
                                   V3(len / 2, 0.4, hh / 2), 0.0, refl(rng, 0.25, 0.45)));
        }
        x += len;
        continue;
      }
      double len = rng.uniform(8.0, 28.0);
      if (cross && x < cross_x - cross_w / 2) len = std::min(len, cross_x - cross_w / 2 - x);
      len = std::max(len, 2.0);
      const double setback = rng.chance(0.5) ? rng.uniform(0.0, 1.0) : rng.uniform(1.0, 5.0);
      const double height = rng.uniform(3.5, 12.0), depth = rng.uniform(8.0, 14.0);
      const double front = facade_base + side * setback;
      const float r = refl(rng, 0.15, 0.45);
      if (len > 10.0 && rng.chance(0.35)) {  // recess in the middle third
        const double recess = rng.uniform(0.8, 2.5), a = len / 3;
        for (const int k : {0, 2})
          out.push_back(Shape::box(SurfaceKind::building, V3(x + a * (k + 0.5), front + side * depth / 2, kz + height / 2),
                                   V3(a / 2, depth / 2, height / 2), 0.0, r));
        out.push_back(Shape::box(SurfaceKind::building, V3(x + a * 1.5, front + side * (recess + depth / 2), kz + height / 2),
                                 V3(a / 2, depth / 2, height / 2), 0.0, r));
      } else {
        out.push_back(Shape::box(SurfaceKind::building, V3(x + len / 2, front + side * depth / 2, kz + height / 2),
                                 V3(len / 2, depth / 2, height / 2), 0.0, r));
      }
      x += len;
    }
    // parked cars along this kerb
    for (double cx = x_lo + rng.uniform(0.0, 6.0); cx < x_hi; cx += rng.uniform(5.5, 8.0)) {
      if (cross && std::abs(cx - cross_x) < cross_w / 2 + 2) continue;
      if (!rng.chance(0.5 * density)) continue;
      add_car(out, rng, cx, kerb_y - side * rng.uniform(1.0, 1.2), rng.uniform(-0.04, 0.04));
    }
    // trees and poles on the sidewalk
    if (rng.chance(0.6)) {
      for (double tx = x_lo + rng.uniform(0.0, 8.0); tx < x_hi; tx += rng.uniform(7.0, 14.0)) {
        if (cross && std::abs(tx - cross_x) < cross_w / 2) continue;
        if (rng.chance(0.8 * std::min(1.0, density))) add_tree(out, rng, tx, kerb_y + side * rng.uniform(0.8, walk - 0.6), kz);
      }
    }
    for (double px = x_lo + rng.uniform(0.0, 20.0); px < x_hi; px += rng.uniform(18.0, 35.0)) {
      if (rng.chance(std::min(1.0, density)))
        out.push_back(Shape::cylinder(SurfaceKind::pole, px, kerb_y + side * 0.45, rng.uniform(0.07, 0.14), kz,
                                      kz + rng.uniform(4.5, 8.0), refl(rng, 0.3, 0.6)));
    }
    const int walkers = static_cast<int>(std::lround(rng.uniform(0.0, 3.0) * density));
    for (int i = 0; i < walkers; ++i)
      add_pedestrian(out, rng, rng.uniform(-20.0, 50.0), kerb_y + side * rng.uniform(0.5, walk - 0.3), kz);
  }
  // the cross street's far side: a row of buildings beyond the crossing on both sides is already there;
  // add buildings lining the cross street, seen through the gap
  if (cross) {
    for (const double side : {1.0, -1.0}) {
      const double y0 = g.road_center_y + side * (g.road_half_width + rng.uniform(8.0, 20.0));
      const double height = rng.uniform(6.0, 15.0);
      for (const double sx : {-1.0, 1.0})
        out.push_back(Shape::box(SurfaceKind::building,
                                 V3(cross_x + sx * (cross_w / 2 + 5.0 + 1.0), y0 + side * 30.0, kz + height / 2),
                                 V3(5.0, 30.0 - 1.0, height / 2), 0.0, refl(rng, 0.15, 0.45)));
    }
  }
  // moving traffic in both lanes, and a car ahead in the ego lane sometimes
  const int traffic = static_cast<int>(std::lround(rng.uniform(0.0, 3.0) * density));
  for (int i = 0; i < traffic; ++i) {
    const bool oncoming = rng.chance(0.6);
    const double y = oncoming ? g.road_center_y + rng.uniform(1.2, 1.8) : rng.uniform(-0.3, 0.3);
    double x = rng.uniform(oncoming ? -40.0 : 8.0, 70.0);
    if (std::abs(x) < 6.0) x += 12.0;
    add_car(out, rng, x, y, rng.uniform(-0.03, 0.03));
  }
  // keep the ego footprint clear
  std::erase_if(out, [](const Shape& s) {
    if (s.kind == SurfaceKind::building) return false;
    if (s.kind == SurfaceKind::car) return s.center.x() > -5.0 && s.center.x() < 8.0 && std::abs(s.center.y()) < 3.5;
    return std::abs(s.center.x()) < 3.0 && std::abs(s.center.y()) < 1.6;
  });
  return scene;
}

}  // namespace pcdist::lidar
