// rotation about the vertical axis: the angle recovered by a least-squares fit, the pivot, z kept.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pcdist/perturb/rotation.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

/// Least-squares angle (2D Procrustes) taking centred xy of a to centred xy of b, degrees.
double fitted_angle_degrees(const Cloud& a, const Cloud& b, const Eigen::Vector2d& pivot) {
  double s = 0.0, c = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    const double ax = a(i, 0) - pivot.x(), ay = a(i, 1) - pivot.y();
    const double bx = b(i, 0) - pivot.x(), by = b(i, 1) - pivot.y();
    s += ax * by - ay * bx;
    c += ax * bx + ay * by;
  }
  return std::atan2(s, c) * 180.0 / std::numbers::pi;
}

Eigen::Vector2d xy_centroid(const Cloud& c) { return c.leftCols<2>().cast<double>().colwise().mean().transpose(); }

TEST(Rotation, FittedAngleMatchesTheRequestedOne) {
  const Cloud x = scanline_cloud(2000, 1);
  for (const double deg : {0.5, 7.0, 45.0, 90.0, 170.0, -30.0}) {
    const Cloud y = perturb::rotate(x, {.degrees = deg});
    EXPECT_NEAR(fitted_angle_degrees(x, y, xy_centroid(x)), deg, 1e-4) << deg;
    EXPECT_NEAR((xy_centroid(y) - xy_centroid(x)).norm(), 0.0, 1e-5) << "centroid pivot stays put";
    EXPECT_EQ(y.col(2), x.col(2));
  }
}

TEST(Rotation, OriginPivotTurnsAboutTheSensor) {
  const Cloud x = scanline_cloud(1000, 2);
  const Cloud y = perturb::rotate(x, {.degrees = 20.0, .pivot = perturb::Pivot::origin});
  EXPECT_NEAR(fitted_angle_degrees(x, y, Eigen::Vector2d::Zero()), 20.0, 1e-4);
  for (Eigen::Index i = 0; i < x.rows(); ++i)  // horizontal range from the sensor is kept
    EXPECT_NEAR(std::hypot(y(i, 0), y(i, 1)), std::hypot(x(i, 0), x(i, 1)), 1e-5);
}

TEST(Rotation, FullTurnAndZeroAreIdentity) {
  const Cloud x = scanline_cloud(500, 3);
  EXPECT_LE((perturb::rotate(x, {.degrees = 0.0}) - x).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_LE((perturb::rotate(x, {.degrees = 360.0}) - x).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_THROW(perturb::rotate(x, {.degrees = INFINITY}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing
