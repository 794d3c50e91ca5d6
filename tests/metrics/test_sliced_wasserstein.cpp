#include "pcdist/metrics/sliced_wasserstein.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "pcdist/metrics/directions.hpp"
#include "support/clouds.hpp"

namespace pcdist::metrics {
namespace {

using namespace pcdist::testing;

/// Oracle for W_p^p between uniform empirical measures of different sizes n and m: repeat every
/// x m times and every y n times (both n m atoms of equal mass) and match sorted values.
double oracle_wpp(const Cloud& x, const Cloud& y, const Eigen::RowVector3d& theta, int p) {
  std::vector<double> a, b;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index r = 0; r < y.rows(); ++r) a.push_back(x.row(i).cast<double>().dot(theta));
  for (Eigen::Index j = 0; j < y.rows(); ++j)
    for (Eigen::Index r = 0; r < x.rows(); ++r) b.push_back(y.row(j).cast<double>().dot(theta));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += std::pow(std::abs(a[k] - b[k]), p);
  return s / static_cast<double>(a.size());
}

double oracle_swd(const Cloud& x, const Cloud& y, const Directions& theta, int p) {
  double s = 0.0;
  for (Eigen::Index l = 0; l < theta.rows(); ++l) s += oracle_wpp(x, y, theta.row(l), p);
  s /= static_cast<double>(theta.rows());
  return p == 1 ? s : std::sqrt(s);
}

TEST(SlicedWasserstein, MatchesSortingOracleForEqualAndUnequalSizes) {
  const Directions theta = random_directions(12, 3);
  const std::vector<std::pair<Cloud, Cloud>> pairs = {
      {uniform_cloud(300, 1), uniform_cloud(300, 2)},  // n = m: plain sorted matching
      {uniform_cloud(30, 3), clustered_cloud(45, 4)},  // n != m: quantile functions
      {scanline_cloud(64, 5), scanline_cloud(40, 6)},
  };
  for (const auto& [x, y] : pairs) {
    for (int p : {1, 2}) {
      const double oracle = oracle_swd(x, y, theta, p);
      const double value = sliced_wasserstein(x, y, {.p = p, .directions = theta}).value;
      EXPECT_NEAR(value, oracle, 1e-6 * oracle) << "n=" << x.rows() << " m=" << y.rows() << " p=" << p;
    }
  }
}

TEST(SlicedWasserstein, HandComputedOneDimensionalCase) {
  // all mass on the x axis, direction e_x: W_1 between {0, 1} and {0.5, 3.5} is (0.5 + 2.5) / 2
  Cloud x(2, 3), y(2, 3);
  x << 0, 0, 0, 1, 0, 0;
  y << 0.5, 0, 0, 3.5, 0, 0;
  Directions ex(1, 3);
  ex << 1, 0, 0;
  EXPECT_DOUBLE_EQ(sliced_wasserstein(x, y, {.directions = ex}).value, 1.5);
  EXPECT_DOUBLE_EQ(sliced_wasserstein(x, y, {.p = 2, .directions = ex}).value, std::sqrt((0.25 + 6.25) / 2));
}

TEST(SlicedWasserstein, PropertiesZeroSymmetryScalingSeed) {
  const Cloud x = uniform_cloud(200, 7), y = clustered_cloud(250, 8);
  for (int p : {1, 2}) {
    EXPECT_EQ(sliced_wasserstein(x, x, {.p = p}).value, 0.0);
    EXPECT_NEAR(sliced_wasserstein(x, y, {.p = p}).value, sliced_wasserstein(y, x, {.p = p}).value, 1e-12);
    const Cloud sx = x * 2.5f, sy = y * 2.5f;
    EXPECT_NEAR(sliced_wasserstein(sx, sy, {.p = p}).value, 2.5 * sliced_wasserstein(x, y, {.p = p}).value, 1e-6);
  }
  EXPECT_EQ(sliced_wasserstein(x, y, {.seed = 5}).value, sliced_wasserstein(x, y, {.seed = 5}).value);
  EXPECT_NE(sliced_wasserstein(x, y, {.seed = 5}).value, sliced_wasserstein(x, y, {.seed = 6}).value);
}

TEST(SlicedWasserstein, SameResultOnOneAndTwoThreads) {
  // 2000 points x 300 projections: above the parallel cut-off (2e5 projected points), three gradient chunks
  const Cloud x = uniform_cloud(1000, 9), y = uniform_cloud(1000, 10);
  const SlicedWassersteinOptions o{.projections = 300, .compute_gradient = true};
  const SlicedWassersteinOptions values_only{.projections = 300};  // one chunk of 1024
  omp_set_num_threads(1);
  const auto one = sliced_wasserstein(x, y, o);
  const auto one_value = sliced_wasserstein(x, y, values_only);
  omp_set_num_threads(2);
  const auto two = sliced_wasserstein(x, y, o);
  const auto two_value = sliced_wasserstein(x, y, values_only);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);  // the parallel path was taken
  EXPECT_EQ(one_value.threads, 1);
  EXPECT_EQ(two_value.threads, 2);
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.gradient, two.gradient);
  EXPECT_EQ(one_value.value, two_value.value);
  EXPECT_EQ(one_value.value, one.value);
}

TEST(SlicedWasserstein, ChunkedValueIsTheUnchunkedSumForLBelowAndAboveAChunk) {
  // Directions are generated and consumed 1024 at a time. The value must still be (1/L) sum_l W_1(l)
  // added in l order, each W_1(l) from a one-direction evaluation (L = 1: the slice itself).
  const Cloud x = uniform_cloud(40, 21), y = clustered_cloud(33, 22);
  for (int L : {1, 1023, 1024, 1025, 2100}) {
    const Directions theta = random_directions(L, 5);
    double sum = 0.0;
    for (int l = 0; l < L; ++l) sum += sliced_wasserstein(x, y, {.directions = theta.row(l)}).value;
    const double streamed = sliced_wasserstein(x, y, {.projections = L, .seed = 5}).value;
    EXPECT_EQ(streamed, sum / L) << "L=" << L;
    EXPECT_EQ(sliced_wasserstein(x, y, {.directions = theta}).value, streamed) << "L=" << L;  // explicit, chunked too
    EXPECT_NEAR(streamed, oracle_swd(x, y, theta, 1), 1e-6 * streamed) << "L=" << L;
    const double p2 = sliced_wasserstein(x, y, {.projections = L, .p = 2, .seed = 5}).value;
    EXPECT_NEAR(p2, oracle_swd(x, y, theta, 2), 1e-6 * p2) << "L=" << L;
  }
}

TEST(SlicedWasserstein, ChunkedGradientIsTheMeanOfPerSliceGradients) {
  // With the gradient, directions come 128 at a time: L = 300 spans three chunks. The value is the one
  // without the gradient (1024 at a time) exactly, and the gradient accumulated per chunk equals the
  // gradient assembled from one-direction evaluations: p = 1: (1/L) sum_l dW_1(l);
  // p = 2: (1/L) sum_l dW_2^2(l) / (2 SWD), with dW_2^2(l) = 2 W_2(l) dW_2(l).
  const Cloud x = uniform_cloud(30, 23);
  const int L = 300;
  const Directions theta = random_directions(L, 9);
  for (const Cloud& y : {uniform_cloud(30, 24), uniform_cloud(21, 25)}) {
    for (int p : {1, 2}) {
      const auto r = sliced_wasserstein(x, y, {.projections = L, .p = p, .seed = 9, .compute_gradient = true});
      EXPECT_EQ(r.value, sliced_wasserstein(x, y, {.projections = L, .p = p, .seed = 9}).value);
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(x.rows(), 3);
      for (int l = 0; l < L; ++l) {
        const auto one = sliced_wasserstein(x, y, {.p = p, .directions = theta.row(l), .compute_gradient = true});
        sum += (p == 1 ? 1.0 : 2.0 * one.value) * one.gradient.cast<double>();
      }
      const Eigen::MatrixXd oracle = p == 1 ? Eigen::MatrixXd(sum / L) : Eigen::MatrixXd(sum / L / (2.0 * r.value));
      EXPECT_LT((r.gradient.cast<double>() - oracle).cwiseAbs().maxCoeff(), 1e-5 * oracle.cwiseAbs().maxCoeff())
          << "p=" << p << " m=" << y.rows();
    }
  }
}

TEST(SlicedWasserstein, ReportsProgressPerChunkAndNeverPrints) {
  const Cloud x = uniform_cloud(20, 1), y = uniform_cloud(20, 2);
  std::vector<std::int64_t> done;
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const auto record = [&](std::int64_t d, std::int64_t total) {
    EXPECT_EQ(total, 2100);
    done.push_back(d);
  };
  sliced_wasserstein(x, y, {.projections = 2100, .progress = record});
  sliced_wasserstein(x, y, {.projections = 300});  // no callback: nothing reported, nothing printed
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(done, (std::vector<std::int64_t>{1024, 2048, 2100}));  // one call per chunk of directions
  done.clear();
  sliced_wasserstein(x, y, {.projections = 300, .compute_gradient = true, .progress = [&](std::int64_t d, std::int64_t) {
                              done.push_back(d);
                            }});
  EXPECT_EQ(done, (std::vector<std::int64_t>{128, 256, 300}));  // gradient chunks
}

TEST(SlicedWasserstein, GradientMatchesFiniteDifferences) {
  // SWD is piecewise smooth with kinks where projections cross; a small step (1e-5, the value is
  // evaluated in double) keeps the central difference off the kinks for these seeds.
  const Cloud x = uniform_cloud(24, 11);
  for (const Cloud& y : {uniform_cloud(24, 12), uniform_cloud(17, 13)}) {
    for (int p : {1, 2}) {
      const SlicedWassersteinOptions options{.projections = 50, .p = p, .seed = 3};
      SlicedWassersteinOptions with_gradient = options;
      with_gradient.compute_gradient = true;
      with_gradient.compute_gradient_y = true;
      const auto r = sliced_wasserstein(x, y, with_gradient);
      const Eigen::MatrixXd analytic = r.gradient.cast<double>();
      const Eigen::MatrixXd fd =
          finite_difference_gradient([&](const Cloud& c) { return sliced_wasserstein(c, y, options).value; }, x, 1e-5f);
      EXPECT_LT((analytic - fd).cwiseAbs().maxCoeff(), 2e-3 * fd.cwiseAbs().maxCoeff())
          << "p=" << p << " m=" << y.rows();
      // d/dY from the same projections and sorts
      const Eigen::MatrixXd analytic_y = r.gradient_y.cast<double>();
      const Eigen::MatrixXd fd_y =
          finite_difference_gradient([&](const Cloud& c) { return sliced_wasserstein(x, c, options).value; }, y, 1e-5f);
      EXPECT_LT((analytic_y - fd_y).cwiseAbs().maxCoeff(), 2e-3 * fd_y.cwiseAbs().maxCoeff())
          << "d/dY p=" << p << " m=" << y.rows();
    }
  }
}

TEST(SlicedWasserstein, MonteCarloEstimateConvergesToTheSliceIntegral) {
  // For X = {0}, Y = {e_z}: W_1 on direction theta is |theta_z|, whose mean on S^2 is 1/2.
  Cloud x = Cloud::Zero(1, 3), y = Cloud::Zero(1, 3);
  y(0, 2) = 1.0f;
  const double value = sliced_wasserstein(x, y, {.projections = 40000, .seed = 1}).value;
  EXPECT_NEAR(value, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / 40000));  // |theta_z| ~ U(0, 1): var 1/12
}

TEST(SlicedWasserstein, RejectsBadOptionsAndInput) {
  const Cloud x = uniform_cloud(10, 1), y = uniform_cloud(10, 2);
  auto message = [&](const SlicedWassersteinOptions& o, const Cloud& a) {
    try {
      sliced_wasserstein(a, y, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({.p = 3}, x).find("sliced_wasserstein: p must be 1 or 2, got 3"), std::string::npos);
  EXPECT_NE(message({.projections = 0}, x).find("pcdist::metrics::sliced_wasserstein: projections must be > 0, got 0"),
            std::string::npos);
  Directions not_unit(1, 3);
  not_unit << 1, 1, 0;
  EXPECT_NE(message({.directions = not_unit}, x).find("sliced_wasserstein: directions: row 0 must be a finite unit vector"), std::string::npos);
  EXPECT_NE(message({}, Cloud(0, 3)).find("cloud X is empty"), std::string::npos);
}

}  // namespace
}  // namespace pcdist::metrics
