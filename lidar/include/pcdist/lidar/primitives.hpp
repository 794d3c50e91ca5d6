#pragma once
/// @file primitives.hpp
/// Analytic ray casting against the simulator's shapes: plane, yawed box, vertical cylinder, ellipsoid.
/// Every function returns the nearest hit with t in (t_min, t_max), or nothing; t is in units of |d|
/// (the simulator passes unit directions, so t is the range in metres).

#include <optional>

#include <Eigen/Core>

namespace pcdist::lidar {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  ///< need not be unit; t scales with it
};

struct RayHit {
  double t = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, facing the ray origin
};

/// Plane n . p = offset (n need not be unit).
std::optional<RayHit> intersect_plane(const Ray& ray, const Eigen::Vector3d& n, double offset, double t_min,
                                      double t_max);

/// Box with centre c, half extents h, rotated by `yaw` (rad) about the vertical axis through c. Slab test in
/// the box frame. A ray starting inside returns the exit point.
std::optional<RayHit> intersect_box(const Ray& ray, const Eigen::Vector3d& c, const Eigen::Vector3d& h, double yaw,
                                    double t_min, double t_max);

/// Vertical cylinder, axis through (cx, cy), radius r, from z0 to z1 (closed by caps).
std::optional<RayHit> intersect_cylinder(const Ray& ray, const Eigen::Vector2d& axis_xy, double r, double z0,
                                         double z1, double t_min, double t_max);

/// Axis-aligned ellipsoid with centre c and semi-axes (a, b, c) = radii.
std::optional<RayHit> intersect_ellipsoid(const Ray& ray, const Eigen::Vector3d& c, const Eigen::Vector3d& radii,
                                          double t_min, double t_max);

}  // namespace pcdist::lidar
