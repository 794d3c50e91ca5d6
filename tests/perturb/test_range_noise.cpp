// range noise: displacement along the sensor ray only (tangential part ~0), range std sigma.

#include <gtest/gtest.h>

#include <cmath>

#include "pcdist/perturb/range_noise.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

TEST(RangeNoise, MovesPointsAlongTheirRaysWithTheRequestedRangeStd) {
  const Cloud x = scanline_cloud(20000, 1);  // 5 .. 11 m from the sensor
  const double sigma = 0.03;
  const Cloud y = perturb::range_noise(x, {.sigma = sigma, .seed = 8});
  double sum = 0.0, sum2 = 0.0, tangential_max = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::Vector3d p = x.row(i).cast<double>().transpose(), q = y.row(i).cast<double>().transpose();
    const Eigen::Vector3d ray = p.normalized(), d = q - p;
    const double radial = d.dot(ray);
    tangential_max = std::max(tangential_max, (d - radial * ray).norm());
    EXPECT_NEAR(q.norm() - p.norm(), radial, 1e-5);
    sum += radial;
    sum2 += radial * radial;
  }
  const double n = double(x.rows()), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd / sigma, 1.0, 0.02);
  EXPECT_LT(tangential_max, 2e-6);  // float rounding at ~10 m only
}

TEST(RangeNoise, CustomOriginAndBadOptions) {
  Cloud x(1, 3);
  x << 1.0f, 2.0f, 3.0f;
  const Cloud y = perturb::range_noise(x, {.sigma = 0.5, .origin = Eigen::Vector3d(1, 2, 0), .seed = 1});
  EXPECT_FLOAT_EQ(y(0, 0), 1.0f);  // the ray from (1, 2, 0) is vertical
  EXPECT_FLOAT_EQ(y(0, 1), 2.0f);
  EXPECT_NE(y(0, 2), 3.0f);
  EXPECT_THROW(perturb::range_noise(x, {.sigma = -0.1}), std::invalid_argument);
  EXPECT_THROW(perturb::range_noise(x, {.sigma = 0.1, .origin = Eigen::Vector3d(NAN, 0, 0)}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::testing
