#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "pcdist/metrics/directions.hpp"
#include "support/clouds.hpp"

namespace pcdist::metrics {
namespace {

using namespace pcdist::testing;

/// docs/metrics.md's definition evaluated literally in O(n^2): C(u, v) = (1/n^2) sum_{i,k} ((u_i - u_k)^2 - (v_i - v_k)^2)^2.
double brute_force_cost(const std::vector<double>& u, const std::vector<double>& v) {
  const auto n = static_cast<double>(u.size());
  double s = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i)
    for (std::size_t k = 0; k < u.size(); ++k) {
      const double d = std::pow(u[i] - u[k], 2) - std::pow(v[i] - v[k], 2);
      s += d * d;
    }
  return s / (n * n);
}

double oracle_sgw(const Cloud& x, const Cloud& y, const Directions& theta) {
  double total = 0.0;
  for (Eigen::Index l = 0; l < theta.rows(); ++l) {
    std::vector<double> u, v;
    for (Eigen::Index i = 0; i < x.rows(); ++i) u.push_back(x.row(i).cast<double>().dot(theta.row(l)));
    for (Eigen::Index i = 0; i < y.rows(); ++i) v.push_back(y.row(i).cast<double>().dot(theta.row(l)));
    std::sort(u.begin(), u.end());
    std::sort(v.begin(), v.end());
    const double same = brute_force_cost(u, v);
    std::reverse(v.begin(), v.end());
    total += std::min(same, brute_force_cost(u, v));
  }
  return total / static_cast<double>(theta.rows());
}

TEST(SlicedGromovWasserstein, MatchesBruteForceDefinition) {
  const Directions theta = random_directions(10, 4);
  const std::vector<std::pair<Cloud, Cloud>> pairs = {
      {uniform_cloud(120, 1), uniform_cloud(120, 2)},
      {clustered_cloud(90, 3), scanline_cloud(90, 4)},
      {scanline_cloud(300, 5), jittered(scanline_cloud(300, 5), 0.05f, 6)},
  };
  for (const auto& [x, y] : pairs) {
    const double oracle = oracle_sgw(x, y, theta);
    EXPECT_NEAR(sliced_gromov_wasserstein(x, y, {.directions = theta}).value, oracle, 1e-8 * oracle + 1e-14);
  }
}

TEST(SlicedGromovWasserstein, ReversedBranchIsChosenForMirroredClouds) {
  // Y = mirror image of X: on every direction the anti-identity matching is exact, so SGW = 0.
  const Cloud x = uniform_cloud(50, 7);
  const Cloud y = -x;
  EXPECT_NEAR(sliced_gromov_wasserstein(x, y).value, 0.0, 1e-12);
}

TEST(SlicedGromovWasserstein, PropertiesZeroSymmetryTranslationScaling) {
  const Cloud x = uniform_cloud(200, 8), y = clustered_cloud(200, 9);
  // 0 up to rounding: the closed form cancels sums of powers (aa + bb - 2ab); the x86-64-v3 sanitized
  // build (FMA contraction) gave 3.2e-18 where the native build gives exactly 0
  EXPECT_NEAR(sliced_gromov_wasserstein(x, x).value, 0.0, 1e-12);
  const double base = sliced_gromov_wasserstein(x, y).value;
  EXPECT_NEAR(sliced_gromov_wasserstein(y, x).value, base, 1e-9 * base);
  Cloud shifted = y;
  shifted.rowwise() += Eigen::RowVector3f(3.0f, -2.0f, 10.0f);
  EXPECT_NEAR(sliced_gromov_wasserstein(x, shifted).value, base, 1e-4 * base);  // float32 shift rounding
  const Cloud sx = x * 2.0f, sy = y * 2.0f;
  EXPECT_NEAR(sliced_gromov_wasserstein(sx, sy).value, 16.0 * base, 1e-9 * 16.0 * base);
}

TEST(SlicedGromovWasserstein, GradientMatchesFiniteDifferences) {
  const Cloud x = uniform_cloud(20, 10), y = clustered_cloud(20, 11);
  const SlicedGromovWassersteinOptions options{.projections = 30, .seed = 2};
  SlicedGromovWassersteinOptions with_gradient = options;
  with_gradient.compute_gradient = true;
  const Eigen::MatrixXd analytic = sliced_gromov_wasserstein(x, y, with_gradient).gradient.cast<double>();
  const Eigen::MatrixXd fd = finite_difference_gradient(
      [&](const Cloud& c) { return sliced_gromov_wasserstein(c, y, options).value; }, x, 1e-4f);
  EXPECT_LT((analytic - fd).cwiseAbs().maxCoeff(), 2e-3 * fd.cwiseAbs().maxCoeff());
}

TEST(SlicedGromovWasserstein, ChunkedValueAndGradientAreTheUnchunkedSums) {
  // Directions are consumed 1024 at a time (128 with the gradient); value and gradient must be
  // (1/L) sum_l of the one-direction evaluations (L = 1: the slice itself), the value added in l order.
  const Cloud x = uniform_cloud(25, 12), y = clustered_cloud(25, 13);
  for (int L : {1, 128, 129, 300, 1025}) {
    const Directions theta = random_directions(L, 6);
    double sum = 0.0;
    Eigen::MatrixXd gradient_sum = Eigen::MatrixXd::Zero(x.rows(), 3);
    for (int l = 0; l < L; ++l) {
      const auto one = sliced_gromov_wasserstein(x, y, {.directions = theta.row(l), .compute_gradient = true});
      sum += one.value;
      gradient_sum += one.gradient.cast<double>();
    }
    const auto r = sliced_gromov_wasserstein(x, y, {.projections = L, .seed = 6, .compute_gradient = true});
    EXPECT_EQ(r.value, sum / L) << "L=" << L;
    EXPECT_EQ(sliced_gromov_wasserstein(x, y, {.projections = L, .seed = 6}).value, r.value) << "L=" << L;
    EXPECT_NEAR(r.value, oracle_sgw(x, y, theta), 1e-8 * r.value) << "L=" << L;
    const Eigen::MatrixXd oracle = gradient_sum / L;
    EXPECT_LT((r.gradient.cast<double>() - oracle).cwiseAbs().maxCoeff(), 1e-5 * oracle.cwiseAbs().maxCoeff()) << "L=" << L;
  }
}

TEST(SlicedGromovWasserstein, SameResultOnOneAndTwoThreads) {
  // 1200 points x 300 projections: above the parallel cut-off (2e5 projected points), three gradient chunks
  const Cloud x = uniform_cloud(600, 14), y = clustered_cloud(600, 15);
  const SlicedGromovWassersteinOptions o{.projections = 300, .compute_gradient = true};
  omp_set_num_threads(1);
  const auto one = sliced_gromov_wasserstein(x, y, o);
  omp_set_num_threads(2);
  const auto two = sliced_gromov_wasserstein(x, y, o);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);  // the parallel path was taken
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.gradient, two.gradient);
}

TEST(SlicedGromovWasserstein, ReportsProgressPerChunk) {
  const Cloud x = uniform_cloud(20, 1), y = uniform_cloud(20, 2);
  std::vector<std::int64_t> done;
  sliced_gromov_wasserstein(x, y, {.projections = 1025, .progress = [&](std::int64_t d, std::int64_t) { done.push_back(d); }});
  EXPECT_EQ(done, (std::vector<std::int64_t>{1024, 1025}));
}

TEST(SlicedGromovWasserstein, RejectsUnequalSizesAndBadOptions) {
  try {
    sliced_gromov_wasserstein(uniform_cloud(10, 1), uniform_cloud(11, 2));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sliced_gromov_wasserstein: needs clouds of equal size"), std::string::npos);
  }
  try {
    sliced_gromov_wasserstein(uniform_cloud(10, 1), uniform_cloud(10, 2), {.projections = -1});
    FAIL();
  } catch (const std::invalid_argument& e) {  // the library names itself and its parameter, no CLI flag
    EXPECT_NE(std::string(e.what()).find("pcdist::metrics::sliced_gromov_wasserstein: projections must be > 0, got -1"),
              std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pcdist::metrics
