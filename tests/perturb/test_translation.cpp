// translation: exact shift length, seeded random direction, explicit direction.

#include <gtest/gtest.h>

#include "pcdist/perturb/translation.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

TEST(Translation, EveryPointMovesByTheSameVectorOfTheRequestedLength) {
  const Cloud x = uniform_cloud(400, 1);
  const Cloud y = perturb::translate(x, {.distance = 0.3, .seed = 9});
  const Eigen::RowVector3d shift = (y.row(0) - x.row(0)).cast<double>();
  EXPECT_NEAR(shift.norm(), 0.3, 1e-6);
  for (Eigen::Index i = 0; i < x.rows(); ++i) EXPECT_LE(((y.row(i) - x.row(i)).cast<double>() - shift).norm(), 1e-6);
  EXPECT_NE(perturb::translate(x, {.distance = 0.3, .seed = 10}), y);  // another seed, another direction
}

TEST(Translation, ExplicitDirectionIsNormalised) {
  const Cloud x = uniform_cloud(50, 2);
  const Cloud y = perturb::translate(x, {.distance = 2.0, .direction = Eigen::Vector3d(0, 0, 5)});
  EXPECT_NEAR(y(3, 2) - x(3, 2), 2.0, 1e-6);
  EXPECT_EQ(y(3, 0), x(3, 0));
  EXPECT_THROW(perturb::translate(x, {.distance = 1.0, .direction = Eigen::Vector3d::Zero()}), std::invalid_argument);
  EXPECT_THROW(perturb::translate(x, {.distance = -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing
