// Ray-primitive intersections against hand-computed cases; the ground height field; the street generator.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pcdist/lidar/primitives.hpp"
#include "pcdist/lidar/scene.hpp"

namespace pcdist::lidar {
namespace {

using V3 = Eigen::Vector3d;

TEST(Primitives, PlaneHitAndParallelMiss) {
  const Ray r{V3(0, 0, 2), V3(1, 0, -1).normalized()};
  const auto h = intersect_plane(r, V3::UnitZ(), 0.0, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(h->normal.z(), 1.0, 1e-12);
  EXPECT_FALSE(intersect_plane(Ray{V3(0, 0, 2), V3::UnitX()}, V3::UnitZ(), 0.0, 0.0, 100.0));
  EXPECT_FALSE(intersect_plane(r, V3::UnitZ(), 0.0, 0.0, 2.0));  // beyond t_max
}

TEST(Primitives, BoxFrontFaceYawedAndInside) {
  // unit box at x = 5: front face at x = 4
  const Ray r{V3::Zero(), V3::UnitX()};
  auto h = intersect_box(r, V3(5, 0, 0), V3(1, 1, 1), 0.0, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 4.0, 1e-12);
  EXPECT_NEAR(h->normal.x(), -1.0, 1e-12);
  // yawed by 45 deg: the corner points at the ray, at 5 - sqrt(2)
  h = intersect_box(r, V3(5, 0, 0), V3(1, 1, 1), std::numbers::pi / 4, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 5.0 - std::sqrt(2.0), 1e-12);
  // from inside: the exit face
  h = intersect_box(r, V3(0, 0, 0), V3(2, 3, 4), 0.0, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 2.0, 1e-12);
  EXPECT_FALSE(intersect_box(r, V3(5, 3, 0), V3(1, 1, 1), 0.0, 0.0, 100.0));
}

TEST(Primitives, CylinderSideCapAndMiss) {
  const Ray r{V3(0, 0, 1), V3::UnitX()};
  auto h = intersect_cylinder(r, Eigen::Vector2d(10, 0), 0.5, 0.0, 3.0, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 9.5, 1e-12);
  EXPECT_NEAR(h->normal.x(), -1.0, 1e-12);
  // grazing offset ray: y = 0.3 -> t = 10 - sqrt(0.25 - 0.09)
  h = intersect_cylinder(Ray{V3(0, 0.3, 1), V3::UnitX()}, Eigen::Vector2d(10, 0), 0.5, 0.0, 3.0, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 10.0 - 0.4, 1e-12);
  // straight down onto the top cap
  h = intersect_cylinder(Ray{V3(10, 0.1, 5), -V3::UnitZ()}, Eigen::Vector2d(10, 0), 0.5, 0.0, 3.0, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 2.0, 1e-12);
  EXPECT_NEAR(h->normal.z(), 1.0, 1e-12);
  // over the top
  EXPECT_FALSE(intersect_cylinder(Ray{V3(0, 0, 4), V3::UnitX()}, Eigen::Vector2d(10, 0), 0.5, 0.0, 3.0, 0.0, 100.0));
}

TEST(Primitives, EllipsoidAxesAndNormal) {
  const V3 c(0, 10, 0), radii(2, 3, 1);
  auto h = intersect_ellipsoid(Ray{V3::Zero(), V3::UnitY()}, c, radii, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 7.0, 1e-12);
  EXPECT_NEAR(h->normal.y(), -1.0, 1e-12);
  h = intersect_ellipsoid(Ray{V3(0, 10, 5), -V3::UnitZ()}, c, radii, 0.0, 100.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 4.0, 1e-12);
  EXPECT_FALSE(intersect_ellipsoid(Ray{V3(3, 0, 0), V3::UnitY()}, c, radii, 0.0, 100.0));
}

TEST(Scene, NearestOfSeveralShapes) {
  Scene s = flat_scene();
  s.shapes.push_back(Shape::box(SurfaceKind::building, V3(20, 0, 5), V3(1, 5, 5), 0.0, 0.3f));
  s.shapes.push_back(Shape::cylinder(SurfaceKind::pole, 10, 0, 0.2, 0.0, 6.0, 0.5f));
  const auto h = s.cast(Ray{V3(0, 0, 1.73), V3::UnitX()}, 0.5, 120.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 9.8, 1e-12);
  EXPECT_EQ(h->kind, SurfaceKind::pole);
  EXPECT_EQ(h->shape, 1);
}

TEST(Scene, CamberedRoadKerbAndSidewalk) {
  Scene s;
  s.ground = Ground{.road_center_y = 0.0, .road_half_width = 4.0, .camber = 0.02, .kerb_height = 0.15};
  // straight down at y = 2: road at z = -0.04
  auto h = s.cast_ground(Ray{V3(0, 2, 1), -V3::UnitZ()}, 0.0, 10.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 1.04, 1e-12);
  EXPECT_EQ(h->kind, SurfaceKind::road);
  h = s.cast_ground(Ray{V3(0, -6, 1), -V3::UnitZ()}, 0.0, 10.0);  // sidewalk
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 0.85, 1e-12);
  EXPECT_EQ(h->kind, SurfaceKind::sidewalk);
  // horizontal ray at z = 0 towards +y: the kerb face at y = 4 (spans -0.08..0.15)
  h = s.cast_ground(Ray{V3(0, 0, 0.0), V3::UnitY()}, 0.0, 10.0);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->t, 4.0, 1e-12);
  EXPECT_EQ(h->kind, SurfaceKind::kerb);
}

TEST(Scene, StreetIsSeededAndHasEveryKindOfObject) {
  const Scene a = make_street(7), b = make_street(7), c = make_street(8);
  ASSERT_EQ(a.shapes.size(), b.shapes.size());
  for (std::size_t i = 0; i < a.shapes.size(); ++i) EXPECT_EQ(a.shapes[i].center, b.shapes[i].center);
  EXPECT_TRUE(a.shapes.size() != c.shapes.size() || a.ground.road_half_width != c.ground.road_half_width);
  int kinds[10] = {};
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    for (const Shape& sh : make_street(seed).shapes) ++kinds[static_cast<int>(sh.kind)];
  for (const SurfaceKind k : {SurfaceKind::building, SurfaceKind::car, SurfaceKind::pole, SurfaceKind::trunk,
                              SurfaceKind::crown, SurfaceKind::pedestrian})
    EXPECT_GT(kinds[static_cast<int>(k)], 0) << to_string(k);
  EXPECT_GT(a.ground.camber, 0.0);
  EXPECT_GT(a.ground.kerb_height, 0.05);
}

}  // namespace
}  // namespace pcdist::lidar
