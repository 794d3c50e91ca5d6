// jitter: noise statistics (mean 0, std sigma per coordinate, independence), clipping, determinism.

#include <gtest/gtest.h>

#include <cmath>

#include "pcdist/perturb/jitter.hpp"
#include "support/clouds.hpp"

namespace pcdist::testing {
namespace {

TEST(Jitter, NoiseHasTheRequestedStandardDeviationPerCoordinate) {
  const Cloud x = uniform_cloud(20000, 1, 10.0f);
  const double sigma = 0.05;
  const Cloud y = perturb::jitter(x, {.sigma = sigma, .seed = 7});
  const Eigen::MatrixXd e = (y - x).cast<double>();
  for (int k = 0; k < 3; ++k) {
    const double mean = e.col(k).mean();
    const double sd = std::sqrt((e.col(k).array() - mean).square().mean());
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(20000.0)) << k;
    EXPECT_NEAR(sd / sigma, 1.0, 0.02) << k;  // relative std of a sample std: 1/sqrt(2n) = 0.5 %
  }
  // coordinates independent: correlation ~ 0
  const double corr = (e.col(0).array() * e.col(1).array()).mean() / (sigma * sigma);
  EXPECT_NEAR(corr, 0.0, 0.03);
  // Gaussian: ~68.3 % within one sigma
  const double within = (e.array().abs() <= sigma).cast<double>().mean();
  EXPECT_NEAR(within, 0.6827, 0.01);
}

TEST(Jitter, ClippingBoundsEverySample) {
  const Cloud x = uniform_cloud(5000, 2);
  const Cloud y = perturb::jitter(x, {.sigma = 0.1, .clip_sigmas = 1.5, .seed = 3});
  const Eigen::ArrayXXd e = (y - x).cast<double>().array().abs();
  EXPECT_LE(e.maxCoeff(), 0.15 + 1e-6);
  EXPECT_GT(e.maxCoeff(), 0.149);  // the bound is reached (about 13 % of samples are clamped)
}

TEST(Jitter, DeterministicFromTheSeedAndIdentityAtZero) {
  const Cloud x = uniform_cloud(300, 3);
  EXPECT_EQ(perturb::jitter(x, {.sigma = 0.02, .seed = 5}), perturb::jitter(x, {.sigma = 0.02, .seed = 5}));
  EXPECT_NE(perturb::jitter(x, {.sigma = 0.02, .seed = 5}), perturb::jitter(x, {.sigma = 0.02, .seed = 6}));
  EXPECT_EQ(perturb::jitter(x, {.sigma = 0.0, .seed = 5}), x);
}

TEST(Jitter, BadOptionsThrowNamingTheFunction) {
  const Cloud x = uniform_cloud(10, 4);
  EXPECT_THROW(perturb::jitter(x, {.sigma = -1.0}), std::invalid_argument);
  EXPECT_THROW(perturb::jitter(x, {.sigma = NAN}), std::invalid_argument);
  EXPECT_THROW(perturb::jitter(x, {.sigma = 0.1, .clip_sigmas = -2.0}), std::invalid_argument);
  EXPECT_THROW(perturb::jitter(Cloud(0, 3), {}), std::invalid_argument);
  try {
    perturb::jitter(x, {.sigma = -1.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pcdist::perturb::jitter"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pcdist::testing
