#include "pcdist/evaluate/bootstrap.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

TEST(Bootstrap, ConstantValuesGiveAPointInterval) {
  const auto i = bootstrap_mean_interval({2.5, 2.5, 2.5}, 500, 0.95, 1);
  EXPECT_DOUBLE_EQ(i.low, 2.5);
  EXPECT_DOUBLE_EQ(i.high, 2.5);
  const auto one = bootstrap_mean_interval({7.0});
  EXPECT_DOUBLE_EQ(one.low, 7.0);
  EXPECT_DOUBLE_EQ(one.high, 7.0);
}

TEST(Bootstrap, TwoValuesExactQuantiles) {
  // n = 2: a resample's mean is 0 (p 1/4), 0.5 (p 1/2) or 1 (p 1/4); the 2.5 % / 97.5 % quantiles of many
  // resamples are therefore 0 and 1 exactly.
  const auto i = bootstrap_mean_interval({0.0, 1.0}, 4000, 0.95, 3);
  EXPECT_DOUBLE_EQ(i.low, 0.0);
  EXPECT_DOUBLE_EQ(i.high, 1.0);
}

TEST(Bootstrap, WidthMatchesTheNormalTheoryIntervalForManyValues) {
  // 200 normal values, sd 1: the mean's 95 % interval is about +-1.96 sd/sqrt(n) (plug-in sd); the bootstrap
  // percentile interval agrees within Monte Carlo error of 4000 resamples (a few percent of the width).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(3.0, 1.0);
  std::vector<double> v(200);
  for (auto& x : v) x = normal(rng);
  double mean = 0, var = 0;
  for (double x : v) mean += x;
  mean /= 200.0;
  for (double x : v) var += (x - mean) * (x - mean);
  const double se = std::sqrt(var / 200.0) / std::sqrt(200.0);
  const auto i = bootstrap_mean_interval(v, 4000, 0.95, 5);
  EXPECT_NEAR(i.high - i.low, 2 * 1.96 * se, 0.1 * 2 * 1.96 * se);
  EXPECT_NEAR((i.high + i.low) / 2, mean, 0.1 * se * 1.96);
}

TEST(Bootstrap, DeterministicPerSeed) {
  const std::vector<double> v{1, 2, 4, 8, 16};
  const auto a = bootstrap_mean_interval(v, 300, 0.9, 42), b = bootstrap_mean_interval(v, 300, 0.9, 42);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
}

TEST(Bootstrap, BadInput) {
  EXPECT_THROW(bootstrap_mean_interval({}), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_interval({1.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_interval({1.0}, 0), std::invalid_argument);
  EXPECT_THROW(bootstrap_mean_interval({1.0}, 10, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate
