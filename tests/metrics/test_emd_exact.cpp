// emd_exact against independent oracles: brute force over all permutations (n <= 7) and a textbook
// O(n^3) Hungarian algorithm written here (n ~ 50-100); properties, gradient and error paths.
#include "pcdist/metrics/emd_exact.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/assignment.hpp"
#include "support/clouds.hpp"
#include "support/expect_throws.hpp"

namespace {

using pcdist::Cloud;
using pcdist::metrics::emd_exact;
using pcdist::metrics::EmdExactOptions;
using pcdist::metrics::GroundCost;
namespace t = pcdist::testing;

double cost_of(const Cloud& x, Eigen::Index i, const Cloud& y, Eigen::Index j, GroundCost cost) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(x(i, k)) - static_cast<double>(y(j, k));
    d2 += d * d;
  }
  return cost == GroundCost::euclidean ? std::sqrt(d2) : d2;
}

/// min over all n! bijections of the mean cost.
double brute_force(const Cloud& x, const Cloud& y, GroundCost cost) {
  std::vector<int> perm(static_cast<std::size_t>(x.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) sum += cost_of(x, i, y, perm[static_cast<std::size_t>(i)], cost);
    best = std::min(best, sum);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best / static_cast<double>(x.rows());
}

/// Classical Hungarian algorithm with row/column potentials (Kuhn-Munkres, O(n^3)), full matrix.
double hungarian(const Cloud& x, const Cloud& y, GroundCost cost) {
  const int n = static_cast<int>(x.rows());
  std::vector<std::vector<double>> a(static_cast<std::size_t>(n + 1), std::vector<double>(static_cast<std::size_t>(n + 1)));
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) a[i][j] = cost_of(x, i - 1, y, j - 1, cost);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n + 1)), v(static_cast<std::size_t>(n + 1));
  std::vector<int> p(static_cast<std::size_t>(n + 1)), way(static_cast<std::size_t>(n + 1));
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(static_cast<std::size_t>(n + 1), inf);
    std::vector<char> used(static_cast<std::size_t>(n + 1), 0);
    do {
      used[j0] = 1;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = a[i0][j] - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double sum = 0.0;
  for (int j = 1; j <= n; ++j) sum += a[p[j]][j];
  return sum / n;
}

using pcdist::testing::is_permutation;

// For n = 1..7, three seeds, both costs, with and without the auction's warm start: the value equals
// the brute-force minimum over all n! bijections, the returned assignment is a permutation whose mean
// cost is the value.
TEST(EmdExact, MatchesBruteForceOverAllPermutations) {
  for (const bool warm : {true, false})
  for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
    for (Eigen::Index n = 1; n <= 7; ++n) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const Cloud x = t::uniform_cloud(n, 100 * seed + static_cast<std::uint64_t>(n));
        const Cloud y = t::uniform_cloud(n, 200 * seed + static_cast<std::uint64_t>(n));
        EmdExactOptions o;
        o.cost = cost;
        o.keep_assignment = true;
        o.warm_start = warm;
        const auto r = emd_exact(x, y, o);
        const double expected = brute_force(x, y, cost);
        EXPECT_NEAR(r.value, expected, 1e-12 * (1.0 + expected)) << "n=" << n << " seed=" << seed;
        ASSERT_TRUE(is_permutation(r.assignment, n));
        double sum = 0.0;
        for (Eigen::Index i = 0; i < n; ++i) sum += cost_of(x, i, y, r.assignment[static_cast<std::size_t>(i)], cost);
        EXPECT_NEAR(sum / static_cast<double>(n), r.value, 1e-12);
        EXPECT_EQ(r.status, pcdist::metrics::Status::converged);
      }
    }
  }
}

// n = 50..100 on uniform, clustered and scan-line clouds, both costs, warm and cold start: equals the
// O(n^3) Hungarian.
TEST(EmdExact, MatchesHungarianOnMediumClouds) {
  for (const bool warm : {true, false}) {
  int seed = 7;
  for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
    for (const Eigen::Index n : {50, 77, 100}) {
      const std::vector<std::pair<Cloud, Cloud>> pairs = {
          {t::uniform_cloud(n, seed), t::uniform_cloud(n, seed + 1)},
          {t::clustered_cloud(n, seed), t::clustered_cloud(n, seed + 1)},
          {t::scanline_cloud(n, seed), t::scanline_cloud(n, seed + 1)},
      };
      ++seed;
      for (const auto& [x, y] : pairs) {
        EmdExactOptions o;
        o.cost = cost;
        o.warm_start = warm;
        const double expected = hungarian(x, y, cost);
        EXPECT_NEAR(emd_exact(x, y, o).value, expected, 1e-11 * (1.0 + expected)) << "n=" << n << " warm=" << warm;
      }
    }
  }
  }
}

// Ties everywhere (duplicates, all points equal) still give the optimum and a permutation.
TEST(EmdExact, DegenerateClouds) {
  Cloud same(5, 3);
  same.setConstant(0.25f);
  EXPECT_EQ(emd_exact(same, same).value, 0.0);
  Cloud y = same;
  y.col(0).array() += 2.0f;
  EXPECT_NEAR(emd_exact(same, y).value, 2.0, 1e-7);
  const Cloud base = t::uniform_cloud(4, 3);
  Cloud dup(8, 3);
  dup << base, base;  // every point twice
  const Cloud other = t::uniform_cloud(8, 4);
  EmdExactOptions o;
  o.keep_assignment = true;
  const auto r = emd_exact(dup, other, o);
  EXPECT_TRUE(is_permutation(r.assignment, 8));
  EXPECT_NEAR(r.value, brute_force(dup, other, GroundCost::euclidean), 1e-12);
  EXPECT_EQ(emd_exact(dup, dup).value, 0.0);
}

// d(X, X) = 0, symmetry, EMD(sX, sY) = s EMD(X, Y) (euclidean; s^2 for squared), translation invariance.
TEST(EmdExact, MetricProperties) {
  const Cloud x = t::uniform_cloud(300, 11);
  const Cloud y = t::clustered_cloud(300, 12);
  EXPECT_EQ(emd_exact(x, x).value, 0.0);
  const double d = emd_exact(x, y).value;
  EXPECT_NEAR(emd_exact(y, x).value, d, 1e-12);
  const Cloud sx = 2.5f * x, sy = 2.5f * y;
  EXPECT_NEAR(emd_exact(sx, sy).value, 2.5 * d, 1e-6 * d);
  EmdExactOptions sq;
  sq.cost = GroundCost::squared_euclidean;
  EXPECT_NEAR(emd_exact(sx, sy, sq).value, 6.25 * emd_exact(x, y, sq).value, 1e-5 * d);
  Cloud tx = x, ty = y;
  tx.rowwise() += Eigen::RowVector3f(3.0f, -1.0f, 0.5f);
  ty.rowwise() += Eigen::RowVector3f(3.0f, -1.0f, 0.5f);
  EXPECT_NEAR(emd_exact(tx, ty).value, d, 1e-5 * d);
}

/// Well-separated X (a jittered grid, spacing 1) and Y = a shuffled copy moved by < 0.15: the optimal
/// assignment is unique and survives the finite-difference step.
std::pair<Cloud, Cloud> separated_pair(std::uint64_t seed) {
  Cloud x(27, 3);
  int r = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c, ++r) x.row(r) << static_cast<float>(a), static_cast<float>(b), static_cast<float>(c);
  x = t::jittered(x, 0.03f, seed);
  Cloud moved = t::jittered(x, 0.05f, seed + 1);
  std::vector<int> order(27);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(static_cast<unsigned>(seed)));
  Cloud y(27, 3);
  for (int i = 0; i < 27; ++i) y.row(i) = moved.row(order[static_cast<std::size_t>(i)]);
  return {x, y};
}

// Analytic gradient through the assignment vs central finite differences of the exact value, both costs.
TEST(EmdExact, GradientMatchesFiniteDifferences) {
  for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
    const auto [x, y] = separated_pair(5);
    EmdExactOptions o;
    o.cost = cost;
    o.compute_gradient = true;
    const auto r = emd_exact(x, y, o);
    ASSERT_EQ(r.gradient.rows(), x.rows());
    const Eigen::MatrixXd fd = t::finite_difference_gradient(
        [&](const Cloud& p) { return emd_exact(p, y, {cost, false, false}).value; }, x, 1e-3f);
    EXPECT_LT((r.gradient.cast<double>() - fd).cwiseAbs().maxCoeff(), 2e-4) << "cost " << static_cast<int>(cost);
  }
}

/// f() must throw std::invalid_argument naming pcdist::metrics::emd_exact and `reason`.
void expect_emd_exact_rejects(const std::function<void()>& f, const std::string& reason) {
  pcdist::testing::expect_invalid_argument(f, "pcdist::metrics::emd_exact", reason);
}

// Empty cloud, NaN / Inf, size mismatch: std::invalid_argument naming the function and the reason.
TEST(EmdExact, RejectsBadInput) {
  const Cloud x = t::uniform_cloud(5, 1);
  expect_emd_exact_rejects([&] { emd_exact(Cloud(0, 3), x); }, "empty");
  expect_emd_exact_rejects([&] { emd_exact(x, Cloud(0, 3)); }, "empty");
  Cloud bad = x;
  bad(2, 1) = std::numeric_limits<float>::quiet_NaN();
  expect_emd_exact_rejects([&] { emd_exact(bad, x); }, "non-finite");
  bad(2, 1) = std::numeric_limits<float>::infinity();
  expect_emd_exact_rejects([&] { emd_exact(x, bad); }, "non-finite");
  expect_emd_exact_rejects([&] { emd_exact(x, t::uniform_cloud(6, 2)); }, "equal size");
}

}  // namespace
