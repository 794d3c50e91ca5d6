#include "pcdist/lidar/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace pcdist::lidar {

namespace {
Eigen::Vector3d facing(Eigen::Vector3d n, const Eigen::Vector3d& d) {
  n.normalize();
  return n.dot(d) > 0 ? Eigen::Vector3d(-n) : n;
}
}  // namespace

std::optional<RayHit> intersect_plane(const Ray& ray, const Eigen::Vector3d& n, double offset, double t_min,
                                      double t_max) {
  const double denom = n.dot(ray.direction);
  if (std::abs(denom) < 1e-15) return std::nullopt;
  const double t = (offset - n.dot(ray.origin)) / denom;
  if (!(t > t_min && t < t_max)) return std::nullopt;
  return RayHit{t, facing(n, ray.direction)};
}

std::optional<RayHit> intersect_box(const Ray& ray, const Eigen::Vector3d& c, const Eigen::Vector3d& h, double yaw,
                                    double t_min, double t_max) {
  const double cs = std::cos(yaw), sn = std::sin(yaw);
  // world -> box frame: rotate by -yaw
  const Eigen::Vector3d o0 = ray.origin - c;
  const Eigen::Vector3d o(cs * o0.x() + sn * o0.y(), -sn * o0.x() + cs * o0.y(), o0.z());
  const Eigen::Vector3d d(cs * ray.direction.x() + sn * ray.direction.y(),
                          -sn * ray.direction.x() + cs * ray.direction.y(), ray.direction.z());
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int axis0 = -1, axis1 = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (std::abs(o[a]) > h[a]) return std::nullopt;
      continue;
    }
    double ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) { t0 = ta; axis0 = a; }
    if (tb < t1) { t1 = tb; axis1 = a; }
    if (t0 > t1) return std::nullopt;
  }
  double t;
  int axis;
  if (t0 > t_min) { t = t0; axis = axis0; }
  else { t = t1; axis = axis1; }
  if (!(t > t_min && t < t_max) || axis < 0) return std::nullopt;
  Eigen::Vector3d nb = Eigen::Vector3d::Zero();
  nb[axis] = 1.0;
  const Eigen::Vector3d n(cs * nb.x() - sn * nb.y(), sn * nb.x() + cs * nb.y(), nb.z());
  return RayHit{t, facing(n, ray.direction)};
}

std::optional<RayHit> intersect_cylinder(const Ray& ray, const Eigen::Vector2d& axis_xy, double r, double z0,
                                         double z1, double t_min, double t_max) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const double ox = o.x() - axis_xy.x(), oy = o.y() - axis_xy.y();
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-18) {
    const double b = ox * d.x() + oy * d.y();
    const double cc = ox * ox + oy * oy - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      for (const double t : {(-b - s) / a, (-b + s) / a}) {
        if (t > t_min && t < t_max && t < best) {
          const double z = o.z() + t * d.z();
          if (z >= z0 && z <= z1) {
            best = t;
            normal = Eigen::Vector3d(ox + t * d.x(), oy + t * d.y(), 0.0);
            break;
          }
        }
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (const double zc : {z0, z1}) {
      const double t = (zc - o.z()) / d.z();
      if (t > t_min && t < t_max && t < best) {
        const double px = ox + t * d.x(), py = oy + t * d.y();
        if (px * px + py * py <= r * r) {
          best = t;
          normal = Eigen::Vector3d::UnitZ();
        }
      }
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  return RayHit{best, facing(normal, d)};
}

std::optional<RayHit> intersect_ellipsoid(const Ray& ray, const Eigen::Vector3d& c, const Eigen::Vector3d& radii,
                                          double t_min, double t_max) {
  const Eigen::Vector3d o = (ray.origin - c).cwiseQuotient(radii);
  const Eigen::Vector3d d = ray.direction.cwiseQuotient(radii);
  const double a = d.squaredNorm(), b = o.dot(d), cc = o.squaredNorm() - 1.0;
  const double disc = b * b - a * cc;
  if (disc < 0 || a < 1e-30) return std::nullopt;
  const double s = std::sqrt(disc);
  for (const double t : {(-b - s) / a, (-b + s) / a}) {
    if (t > t_min && t < t_max) {
      const Eigen::Vector3d p = o + t * d;  // unit sphere point; normal = grad = p / radii
      return RayHit{t, facing(p.cwiseQuotient(radii), ray.direction)};
    }
  }
  return std::nullopt;
}

}  // namespace pcdist::lidar
