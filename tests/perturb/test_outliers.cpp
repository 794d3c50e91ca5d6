// outlier injection: the replaced fraction, uniform in the bounding box, others untouched.

#include <gtest/gtest.h>

#include "pcdist/perturb/outliers.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

TEST(Outliers, ReplacesTheRequestedFractionByUniformBoxPoints) {
  const Cloud x = scanline_cloud(4000, 1);
  std::vector<std::uint8_t> replaced;
  const Cloud y = perturb::inject_outliers(x, {.fraction = 0.25, .seed = 2}, &replaced);
  EXPECT_EQ(std::count(replaced.begin(), replaced.end(), 1), 1000);
  const Eigen::RowVector3f lo = x.colwise().minCoeff(), hi = x.colwise().maxCoeff();
  Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    if (!replaced[i]) {
      EXPECT_EQ(y.row(i), x.row(i));
      continue;
    }
    EXPECT_TRUE((y.row(i).array() >= lo.array()).all() && (y.row(i).array() <= hi.array()).all());
    mean += ((y.row(i) - lo).array() / (hi - lo).array()).matrix().cast<double>();
  }
  mean /= 1000.0;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mean[k], 0.5, 0.03) << k;  // uniform: mean 1/2, sd 0.29/sqrt(1000)
  EXPECT_THROW(perturb::inject_outliers(x, {.fraction = 1.5}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing
