// scaling about the centroid: distances to the centroid scale by the factor, centroid fixed.

#include <gtest/gtest.h>

#include "pcdist/perturb/scaling.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

TEST(Scaling, DistancesToTheCentroidScaleByTheFactor) {
  const Cloud x = uniform_cloud(300, 1, 4.0f);
  const Cloud y = perturb::scale(x, {.factor = 1.25});
  const Eigen::RowVector3d cx = x.cast<double>().colwise().mean(), cy = y.cast<double>().colwise().mean();
  EXPECT_LE((cx - cy).norm(), 1e-5);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    EXPECT_NEAR((y.row(i).cast<double>() - cy).norm(), 1.25 * (x.row(i).cast<double>() - cx).norm(), 1e-5);
  EXPECT_EQ(perturb::scale(x, {.factor = 1.0}), x);
  EXPECT_THROW(perturb::scale(x, {.factor = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing
