#pragma once
/// @file scene.hpp
/// The simulator's world: a ground height field (cambered road, kerbs, sidewalks) plus a list of shapes
/// (yawed boxes, vertical cylinders, ellipsoids), and the seeded procedural street that fills it.
/// Scene frame: metres, z up, the road crown at z = 0; the sensor stands at (0, 0, mount height)
/// and looks along +x rotated by sensor_yaw_rad.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/lidar/primitives.hpp"

namespace pcdist::lidar {

enum class SurfaceKind : std::uint8_t { road, kerb, sidewalk, building, vegetation, car, pole, trunk, crown, pedestrian };
std::string_view to_string(SurfaceKind kind);

/// Ground: road z = -camber * |y - road_center_y| for |y - road_center_y| < road_half_width, a vertical kerb
/// face there, and flat ground (sidewalks, yards, side streets) at z = kerb_height beyond.
struct Ground {
  double road_center_y = 0.0;
  double road_half_width = 1e6;  ///< a huge value: one flat plane
  double camber = 0.0;           ///< slope of each road half (0.02 = 2 %)
  double kerb_height = 0.0;
  float road_reflectance = 0.22f, kerb_reflectance = 0.35f, sidewalk_reflectance = 0.28f;
};

struct Shape {
  enum class Type : std::uint8_t { box, cylinder, ellipsoid };
  Type type = Type::box;
  SurfaceKind kind = SurfaceKind::building;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< box/ellipsoid centre; cylinder: (axis x, axis y, unused)
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    ///< box half extents; ellipsoid radii; cylinder (r, z0, z1)
  double yaw = 0.0;                                  ///< boxes only
  float reflectance = 0.3f;

  static Shape box(SurfaceKind kind, const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw,
                   float reflectance);
  static Shape cylinder(SurfaceKind kind, double x, double y, double radius, double z0, double z1, float reflectance);
  static Shape ellipsoid(SurfaceKind kind, const Eigen::Vector3d& center, const Eigen::Vector3d& radii,
                         float reflectance);

  /// The shape's footprint as a circle in the xy plane (centre, radius) that contains it.
  [[nodiscard]] Eigen::Vector3d bounding_circle() const;  // (cx, cy, r)
  [[nodiscard]] std::optional<RayHit> intersect(const Ray& ray, double t_min, double t_max) const;
};

struct SceneHit {
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  float reflectance = 0.0f;
  SurfaceKind kind = SurfaceKind::road;
  int shape = -1;  ///< index into Scene::shapes, -1 for the ground
};

struct Scene {
  Ground ground;
  std::vector<Shape> shapes;
  double sensor_yaw_rad = 0.0;  ///< heading of the sensor's x axis in the scene frame

  /// Nearest hit of the ground and all shapes with t in (t_min, t_max). O(#shapes).
  [[nodiscard]] std::optional<SceneHit> cast(const Ray& ray, double t_min, double t_max) const;
  /// Same, testing the ground and only the listed shapes (the simulator's per-column candidates).
  [[nodiscard]] std::optional<SceneHit> cast(const Ray& ray, double t_min, double t_max,
                                             std::span<const int> candidates) const;
  /// The ground alone.
  [[nodiscard]] std::optional<SceneHit> cast_ground(const Ray& ray, double t_min, double t_max) const;
};

/// Knobs of the procedural street (defaults tuned against the KITTI sample scans, see results/lidar/).
struct StreetOptions {
  double ahead_m = 140.0, behind_m = 90.0;  ///< street extent along x from the sensor
  double object_density = 1.0;              ///< scales the number of cars, trees, poles, pedestrians
};

/// A seeded street: cambered road with kerbs and sidewalks, building facades with gaps (yards, side
/// streets) and recesses, hedges, parked and moving cars (body + cabin boxes), poles, trees (trunk +
/// ellipsoid crown), pedestrians (cylinder + head). The sensor drives in the right lane.
/// @param seed the same seed gives the same scene on any platform (SplitMix64, pcdist/random.hpp).
Scene make_street(std::uint64_t seed, const StreetOptions& options = {});

/// An empty, infinite flat plane at z = 0 (the sensor at mount height above it).
Scene flat_scene();

}  // namespace pcdist::lidar
