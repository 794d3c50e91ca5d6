#include "pcdist/metrics/directions.hpp"

#include <gtest/gtest.h>

namespace pcdist::metrics {
namespace {

TEST(RandomDirections, UnitNormDeterministicAndUniformOnTheSphere) {
  const Directions d = random_directions(20000, 42);
  for (Eigen::Index l = 0; l < d.rows(); ++l) ASSERT_NEAR(d.row(l).norm(), 1.0, 1e-12);
  EXPECT_EQ(d, random_directions(20000, 42));
  EXPECT_NE(d.row(0), random_directions(1, 43).row(0));
  // uniform on S^2: E[theta] = 0, E[theta theta^T] = I / 3; standard errors ~ 0.004 and ~ 0.002
  const Eigen::RowVector3d mean = d.colwise().mean();
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 0.02);
  const Eigen::Matrix3d second = d.transpose() * d / double(d.rows());
  EXPECT_LT((second - Eigen::Matrix3d::Identity() / 3.0).cwiseAbs().maxCoeff(), 0.015);
}

TEST(RandomDirections, RejectsNonPositiveCount) {
  EXPECT_THROW(random_directions(0, 1), std::invalid_argument);
  EXPECT_THROW(random_directions(-3, 1), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::metrics
