#include "pcdist/metrics/nearest_neighbors.hpp"

#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "support/clouds.hpp"
#include "support/naive.hpp"

namespace pcdist::metrics {
namespace {

using testing::naive_min_squared;
using testing::uniform_cloud;

void expect_exact(const NearestNeighbors& nn, const Cloud& query, const Cloud& reference) {
  const auto oracle = naive_min_squared(query, reference);
  ASSERT_EQ(nn.index.size(), static_cast<size_t>(query.rows()));
  for (Eigen::Index i = 0; i < query.rows(); ++i) {
    // the found point is at the true minimum distance (up to float32 rounding of the search)
    EXPECT_NEAR(nn.squared_distance[i], oracle[i], 1e-6 * (1.0 + oracle[i])) << "query " << i;
    EXPECT_DOUBLE_EQ(nn.squared_distance[i], testing::naive_squared_distance(query, i, reference, nn.index[i]));
  }
}

TEST(NearestNeighbors, BruteForceAndKdTreeMatchNaiveSearch) {
  const Cloud x = uniform_cloud(700, 1);
  const Cloud y = uniform_cloud(333, 2);  // not a multiple of the SIMD width: padding is exercised
  for (NeighborSearch search : {NeighborSearch::brute_force, NeighborSearch::kd_tree, NeighborSearch::morton_blocks,
                                NeighborSearch::automatic}) {
    const BidirectionalNeighbors nn = bidirectional_nearest_neighbors(x, y, search);
    expect_exact(nn.x_to_y, x, y);
    expect_exact(nn.y_to_x, y, x);
    expect_exact(nearest_neighbors(x, y, search), x, y);
  }
}

/// The block search must return exactly the brute force's rows (same float distances, same ties).
void expect_same_as_brute_force(const Cloud& x, const Cloud& y) {
  const auto oracle = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
  const auto blocks = bidirectional_nearest_neighbors(x, y, NeighborSearch::morton_blocks);
  EXPECT_EQ(blocks.x_to_y.index, oracle.x_to_y.index);
  EXPECT_EQ(blocks.y_to_x.index, oracle.y_to_x.index);
  EXPECT_EQ(nearest_neighbors(x, y, NeighborSearch::morton_blocks).index, oracle.x_to_y.index);
}

TEST(NearestNeighbors, MortonBlocksEqualBruteForce) {
  // sizes around the 8-point blocks and the groups (partial last blocks, a 1-point reference)
  for (const auto& [n, m] : std::vector<std::pair<Eigen::Index, Eigen::Index>>{{1, 1}, {1, 9}, {9, 1}, {7, 8}, {17, 63}, {700, 333}, {3000, 2999}}) {
    SCOPED_TRACE(::testing::Message() << n << " x " << m);
    expect_same_as_brute_force(uniform_cloud(n, 21 + n), uniform_cloud(m, 22 + m));
  }
  // far-apart clusters (boxes of several groups), scan lines (thin, elongated blocks), a scaled cloud
  expect_same_as_brute_force(testing::clustered_cloud(2000, 23), testing::clustered_cloud(1500, 24));
  expect_same_as_brute_force(testing::scanline_cloud(2500, 25), testing::scanline_cloud(2500, 26));
  expect_same_as_brute_force(uniform_cloud(1000, 27, 50.0f), uniform_cloud(1200, 28, 50.0f));
}

TEST(NearestNeighbors, MortonBlocksTiesAndDuplicatesGoToTheLowestRow) {
  // Y twice over (every nearest point tied with its copy), X on a coarse grid of Y's points and all
  // of X one point for the other direction: ties everywhere, the lowest row must win
  const Cloud half = uniform_cloud(600, 29);
  Cloud y(1200, 3);
  y << half, half;
  Cloud x(900, 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) x.row(i) = half.row((i * 7) % half.rows());
  expect_same_as_brute_force(x, y);
  expect_same_as_brute_force(Cloud::Constant(300, 3, 0.25f), y);
  const auto nn = bidirectional_nearest_neighbors(x, y, NeighborSearch::morton_blocks);
  for (Eigen::Index i = 0; i < x.rows(); ++i) ASSERT_EQ(nn.x_to_y.index[i], (i * 7) % half.rows()) << i;
}

TEST(NearestNeighbors, MortonBlocksIndependentOfThreadCount) {
  const Cloud x = testing::scanline_cloud(4099, 30), y = testing::scanline_cloud(4093, 31);  // parallel sizes
  omp_set_num_threads(1);
  const auto one = bidirectional_nearest_neighbors(x, y, NeighborSearch::morton_blocks);
  omp_set_num_threads(2);
  const auto two = bidirectional_nearest_neighbors(x, y, NeighborSearch::morton_blocks);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(one.x_to_y.index, two.x_to_y.index);
  EXPECT_EQ(one.y_to_x.index, two.y_to_x.index);
  expect_exact(two.x_to_y, x, y);
}

TEST(NearestNeighbors, LargerThanOneBlockOfColumns) {
  const Cloud x = uniform_cloud(50, 3);
  const Cloud y = uniform_cloud(2500, 4);  // several 1024-column blocks
  const BidirectionalNeighbors nn = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
  expect_exact(nn.x_to_y, x, y);
  expect_exact(nn.y_to_x, y, x);
}

TEST(NearestNeighbors, TiesGoToLowestIndexWhateverTheThreadCount) {
  // Y: 1050 points, then the same 1050 again (every point tied with its copy); X: 2100 copies of one
  // point (every y has 2100 tied nearest points). 2100 x 2104 pairs: above the parallel cut-off (4e6).
  const Cloud half = uniform_cloud(1050, 11);
  Cloud y(2100, 3);
  y << half, half;
  const Cloud x = Cloud::Constant(2100, 3, 0.5f);
  Eigen::Index nearest = 0;  // oracle: the lowest index of the minimum over the first copy
  for (Eigen::Index j = 1; j < half.rows(); ++j)
    if ((half.row(j).array() - 0.5f).square().sum() < (half.row(nearest).array() - 0.5f).square().sum()) nearest = j;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const auto nn = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
    EXPECT_EQ(nn.threads, threads);  // 2: the parallel path was taken
    for (Eigen::Index i = 0; i < x.rows(); ++i) ASSERT_EQ(nn.x_to_y.index[i], nearest) << i;
    for (Eigen::Index j = 0; j < y.rows(); ++j) ASSERT_EQ(nn.y_to_x.index[j], 0) << j;  // all x coincide
  }
  omp_set_num_threads(omp_get_num_procs());
}

TEST(NearestNeighbors, ResultIndependentOfThreadCount) {
  // 2100 x 2104 (padded) pairs: above the brute force's parallel cut-off (4e6 pairs)
  const Cloud x = uniform_cloud(2099, 5), y = uniform_cloud(2101, 6);
  omp_set_num_threads(1);
  const auto one = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
  const auto kd_one = nearest_neighbors(x, y, NeighborSearch::kd_tree);
  omp_set_num_threads(2);
  const auto two = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
  const auto kd_two = nearest_neighbors(x, y, NeighborSearch::kd_tree);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);  // the parallel path was taken
  EXPECT_EQ(kd_one.threads, 1);
  EXPECT_EQ(kd_two.threads, 2);
  EXPECT_EQ(one.x_to_y.index, two.x_to_y.index);
  EXPECT_EQ(one.y_to_x.index, two.y_to_x.index);
  EXPECT_EQ(kd_one.index, kd_two.index);
}

TEST(NearestNeighbors, WorksInsideAnOuterParallelRegion) {
  // regression: per-thread buffers were sized by omp_get_max_threads(), which inside a parallel
  // region is not the size of the (nested, serialised) team -> out-of-bounds reads
  const Cloud x = uniform_cloud(2100, 7), y = uniform_cloud(2100, 8);  // above the parallel threshold
  const auto serial = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
  bool all_equal = true;
#pragma omp parallel num_threads(2) reduction(&& : all_equal)
  {
    const auto inner = bidirectional_nearest_neighbors(x, y, NeighborSearch::brute_force);
    all_equal = inner.x_to_y.index == serial.x_to_y.index && inner.y_to_x.index == serial.y_to_x.index;
  }
  EXPECT_TRUE(all_equal);
}

}  // namespace
}  // namespace pcdist::metrics
