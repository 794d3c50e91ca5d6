#include "pcdist/metrics/hausdorff.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <omp.h>

#include "support/clouds.hpp"
#include "support/naive.hpp"

namespace pcdist::metrics {
namespace {

using namespace pcdist::testing;

double naive_directed(const Cloud& a, const Cloud& b) {
  double worst = 0.0;
  for (double d2 : naive_min_squared(a, b)) worst = std::max(worst, d2);
  return std::sqrt(worst);
}

TEST(Hausdorff, HandComputedCaseIsNotTheSquaredSum) {
  Cloud x(2, 3), y(2, 3);
  x << 0, 0, 0, 3, 0, 0;
  y << 0, 0, 0, 0, 4, 0;
  // X -> Y: point (3,0,0) is 3 from the origin; Y -> X: (0,4,0) is 4 from the origin.
  const HausdorffResult r = hausdorff(x, y);
  EXPECT_DOUBLE_EQ(r.forward, 3.0);
  EXPECT_DOUBLE_EQ(r.backward, 4.0);
  EXPECT_DOUBLE_EQ(r.value, 4.0);  // PU-GAN would report 3^2 + 4^2 = 25
  EXPECT_EQ(r.x_index, 0);
  EXPECT_EQ(r.y_index, 1);
}

TEST(Hausdorff, MatchesNaiveOracle) {
  const std::vector<std::pair<Cloud, Cloud>> pairs = {
      {uniform_cloud(500, 1), uniform_cloud(400, 2)},
      {clustered_cloud(300, 3), clustered_cloud(350, 4)},
      {scanline_cloud(600, 5), jittered(scanline_cloud(600, 5), 0.03f, 6)},
  };
  for (const auto& [x, y] : pairs) {
    const double oracle = std::max(naive_directed(x, y), naive_directed(y, x));
    for (NeighborSearch search : {NeighborSearch::automatic, NeighborSearch::brute_force, NeighborSearch::kd_tree}) {
      EXPECT_NEAR(hausdorff(x, y, {.search = search}).value, oracle, 1e-9 * oracle);
    }
  }
}

// The default early-break search (random visiting order, Morton-ordered Y, stop at the first y closer than
// the running maximum) against the full brute-force pass: the same directed distances and attaining pairs,
// on clouds with exact ties (duplicated points), a single point, identical clouds, disjoint clusters, a
// near copy (tiny HD: the early break's worst case), and sizes across the parallel cut-off.
TEST(Hausdorff, EarlyBreakSearchEqualsTheFullSearch) {
  Cloud dup = uniform_cloud(300, 41);
  dup.bottomRows(100) = dup.topRows(100);  // exact duplicates: equal nearest distances
  Cloud far = clustered_cloud(400, 42);
  far.col(0).array() += 50.0f;
  const std::vector<std::pair<Cloud, Cloud>> pairs = {
      {uniform_cloud(500, 1), uniform_cloud(400, 2)},
      {dup, uniform_cloud(250, 43)},
      {uniform_cloud(250, 44), dup},
      {uniform_cloud(1, 45), uniform_cloud(37, 46)},
      {scanline_cloud(700, 47), scanline_cloud(700, 47)},
      {scanline_cloud(3000, 53), scanline_cloud(3000, 53).topRows(1500)},  // a subset: every Y -> X distance 0, all tied
      {scanline_cloud(3000, 53).topRows(1500), scanline_cloud(3000, 53)},  // every distance 0: all tied
      {scanline_cloud(2100, 48), jittered(scanline_cloud(2100, 48), 0.002f, 49)},
      {clustered_cloud(300, 50), far},
      {uniform_cloud(3000, 51), clustered_cloud(2500, 52)},
      {scanline_cloud(8192, 54), jittered(scanline_cloud(8192, 55), 0.01f, 56)},  // the whole-scan validation size
  };
  for (const auto& [x, y] : pairs) {
    const HausdorffResult full = hausdorff(x, y, {.search = NeighborSearch::brute_force});
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      const HausdorffResult fast = hausdorff(x, y);
      EXPECT_EQ(fast.forward, full.forward) << x.rows() << " x " << y.rows();
      EXPECT_EQ(fast.backward, full.backward) << x.rows() << " x " << y.rows();
      EXPECT_EQ(fast.forward_pair, full.forward_pair) << x.rows() << " x " << y.rows();
      EXPECT_EQ(fast.backward_pair, full.backward_pair) << x.rows() << " x " << y.rows();
      EXPECT_EQ(fast.value, full.value);
    }
    omp_set_num_threads(omp_get_num_procs());
  }
}

TEST(Hausdorff, PropertiesZeroSymmetryScaling) {
  const Cloud x = uniform_cloud(200, 7), y = clustered_cloud(150, 8);
  EXPECT_EQ(hausdorff(x, x).value, 0.0);
  EXPECT_DOUBLE_EQ(hausdorff(x, y).value, hausdorff(y, x).value);
  const Cloud sx = x * 3.0f, sy = y * 3.0f;
  EXPECT_NEAR(hausdorff(sx, sy).value, 3.0 * hausdorff(x, y).value, 1e-6);
}

TEST(Hausdorff, SubgradientMatchesFiniteDifferencesInBothDirections) {
  // forward-attained and backward-attained cases
  const Cloud x = uniform_cloud(20, 9);
  Cloud y_near = jittered(x, 0.01f, 10);
  y_near(4, 0) += 0.8f;  // Y's outlier: HD attained from Y's side
  Cloud x_out = x;
  x_out(7, 2) += 0.9f;   // X's outlier: HD attained from X's side
  for (const auto& [px, py] : {std::pair{x, y_near}, std::pair{x_out, jittered(x, 0.01f, 11)}}) {
    const HausdorffResult r = hausdorff(px, py, {.compute_gradient = true});
    const Eigen::MatrixXd fd =
        finite_difference_gradient([&](const Cloud& p) { return hausdorff(p, py).value; }, px, 1e-4f);
    EXPECT_LT((r.gradient.cast<double>() - fd).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_NEAR(r.gradient.row(r.x_index).norm(), 1.0, 1e-6);  // unit vector at the attaining point
  }
}

TEST(Hausdorff, SameResultOnOneAndTwoThreads) {
  // 2100 x 2100 pairs: above the early-break search's parallel cut-off (4e6 pairs)
  const Cloud x = uniform_cloud(2100, 31), y = clustered_cloud(2100, 32);
  omp_set_num_threads(1);
  const auto one = hausdorff(x, y, {.compute_gradient = true});
  omp_set_num_threads(2);
  const auto two = hausdorff(x, y, {.compute_gradient = true});
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);  // the parallel path was taken
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.gradient, two.gradient);
}

TEST(Hausdorff, RejectsBadInput) {
  EXPECT_THROW(hausdorff(Cloud(0, 3), uniform_cloud(3, 1)), std::invalid_argument);
  Cloud bad = uniform_cloud(3, 1);
  bad(0, 0) = std::nanf("");
  EXPECT_THROW(hausdorff(uniform_cloud(3, 2), bad), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::metrics
