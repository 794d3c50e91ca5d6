#include "pcdist/metrics/chamfer.hpp"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>
#include <omp.h>

#include "support/clouds.hpp"
#include "support/naive.hpp"

namespace pcdist::metrics {
namespace {

using namespace pcdist::testing;

double naive_chamfer(const Cloud& x, const Cloud& y, bool squared) {
  auto mean = [&](const std::vector<double>& d2) {
    double s = 0.0;
    for (double d : d2) s += squared ? d : std::sqrt(d);
    return s / static_cast<double>(d2.size());
  };
  return mean(naive_min_squared(x, y)) + mean(naive_min_squared(y, x));
}

TEST(Chamfer, HandComputedTwoPointCase) {
  Cloud x(2, 3), y(1, 3);
  x << 0, 0, 0, 2, 0, 0;
  y << 0, 1, 0;
  // X -> Y: d^2 = 1 and 5, mean 3.  Y -> X: nearest is (0,0,0), d^2 = 1.
  const ChamferResult r = chamfer(x, y);
  EXPECT_DOUBLE_EQ(r.forward, 3.0);
  EXPECT_DOUBLE_EQ(r.backward, 1.0);
  EXPECT_DOUBLE_EQ(r.value, 4.0);
  const ChamferResult plain = chamfer(x, y, {.squared = false});
  EXPECT_DOUBLE_EQ(plain.value, (1.0 + std::sqrt(5.0)) / 2.0 + 1.0);
}

TEST(Chamfer, MatchesNaiveOracleOnRandomClusteredAndScanlineClouds) {
  const std::vector<std::pair<Cloud, Cloud>> pairs = {
      {uniform_cloud(500, 1), uniform_cloud(400, 2)},
      {clustered_cloud(300, 3), clustered_cloud(350, 4)},
      {scanline_cloud(600, 5), jittered(scanline_cloud(600, 5), 0.03f, 6)},
  };
  for (const auto& [x, y] : pairs) {
    for (bool squared : {true, false}) {
      for (NeighborSearch search : {NeighborSearch::brute_force, NeighborSearch::kd_tree, NeighborSearch::morton_blocks}) {
        const double oracle = naive_chamfer(x, y, squared);
        EXPECT_NEAR(chamfer(x, y, {.squared = squared, .search = search}).value, oracle, 1e-9 * oracle);
      }
    }
  }
}

TEST(Chamfer, ZeroOnIdenticalCloudsAndSymmetric) {
  const Cloud x = uniform_cloud(257, 7), y = uniform_cloud(190, 8);
  EXPECT_EQ(chamfer(x, x).value, 0.0);
  EXPECT_DOUBLE_EQ(chamfer(x, y).value, chamfer(y, x).value);
}

TEST(Chamfer, ScalesWithSquareOfScale) {
  const Cloud x = uniform_cloud(300, 9), y = uniform_cloud(300, 10);
  const double base = chamfer(x, y).value;
  for (float s : {0.5f, 4.0f}) {
    const Cloud sx = x * s, sy = y * s;
    EXPECT_NEAR(chamfer(sx, sy).value, double(s) * s * base, 1e-5 * s * s * base);
    EXPECT_NEAR(chamfer(sx, sy, {.squared = false}).value, s * chamfer(x, y, {.squared = false}).value,
                1e-5 * s * base);
  }
}

TEST(Chamfer, KeepsNearestIndices) {
  const Cloud x = uniform_cloud(40, 11), y = uniform_cloud(30, 12);
  const ChamferResult r = chamfer(x, y, {.keep_indices = true});
  ASSERT_EQ(r.nearest_in_y.size(), 40u);
  ASSERT_EQ(r.nearest_in_x.size(), 30u);
  const auto oracle = naive_min_squared(x, y);
  for (int i = 0; i < 40; ++i) EXPECT_NEAR(naive_squared_distance(x, i, y, r.nearest_in_y[i]), oracle[i], 1e-6);
}

TEST(Chamfer, GradientMatchesFiniteDifferences) {
  const Cloud x = uniform_cloud(30, 13), y = uniform_cloud(25, 14);
  for (bool squared : {true, false}) {
    const ChamferResult r = chamfer(x, y, {.squared = squared, .compute_gradient = true});
    const Eigen::MatrixXd fd = finite_difference_gradient(
        [&](const Cloud& p) { return chamfer(p, y, {.squared = squared}).value; }, x, 1e-4f);
    const Eigen::MatrixXd analytic = r.gradient.cast<double>();
    EXPECT_LT((analytic - fd).cwiseAbs().maxCoeff(), 1e-4 * fd.cwiseAbs().maxCoeff()) << "squared=" << squared;
  }
}

TEST(Chamfer, SameResultOnOneAndTwoThreads) {
  // 2100 x 2104 (padded) pairs: brute force, above its parallel cut-off (4e6 pairs)
  const Cloud x = uniform_cloud(2100, 31), y = clustered_cloud(2100, 32);
  omp_set_num_threads(1);
  const auto one = chamfer(x, y, {.compute_gradient = true});
  omp_set_num_threads(2);
  const auto two = chamfer(x, y, {.compute_gradient = true});
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);  // the parallel path was taken
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.gradient, two.gradient);
}

TEST(Chamfer, RejectsEmptyAndNonFiniteClouds) {
  const Cloud good = uniform_cloud(5, 15);
  EXPECT_THROW(
      {
        try {
          chamfer(Cloud(0, 3), good);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "pcdist::metrics::chamfer: cloud X is empty");
          throw;
        }
      },
      std::invalid_argument);
  Cloud bad = good;
  bad(3, 1) = std::nanf("");
  try {
    chamfer(good, bad);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cloud Y has a non-finite coordinate (nan) in point 3"), std::string::npos)
        << e.what();
  }
  bad(3, 1) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(chamfer(bad, good), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::metrics
