// The patch partition: a hand-computed case, the invariants (exact sizes, disjoint patches and tiles, each
// patch in its own box), patch_of_nearest against brute force, and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include "pcdist/lidar/patch_partition.hpp"

namespace pcdist::lidar {
namespace {

Cloud street_cloud(Eigen::Index n, unsigned seed) {  // a 40 m x 20 m street, 2 m high
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) c.row(i) << 40.0f * u(rng), 20.0f * u(rng) - 10.0f, 2.0f * u(rng) - 1.7f;
  return c;
}

// Ten points on a line, shuffled, patches of 3: the first cut keeps 3 + floor(1 * 1 / 3) = 3 points (x 0-2),
// the next 3 + floor(1 * 1 / 2) = 3 (x 3-5), and the last set (x 6-9, centroid 7.5) keeps the three nearest
// its centroid, 7 and 8 (0.5 away) and, of 6 and 9 (1.5 away), the lower row.
TEST(PatchPartition, TenPointsOnALine) {
  const std::vector<int> x = {9, 3, 0, 7, 5, 1, 8, 6, 2, 4};  // row r holds the point at x[r]
  Cloud c(10, 3);
  for (int r = 0; r < 10; ++r) c.row(r) << static_cast<float>(x[r]), 0.0f, 0.0f;
  const auto p = partition_patches(c, 3, 1);
  ASSERT_EQ(p.patches.size(), 3u);
  auto xs = [&](const std::vector<Eigen::Index>& rows) {
    std::set<int> s;
    for (const auto r : rows) s.insert(x[static_cast<std::size_t>(r)]);
    return s;
  };
  EXPECT_EQ(xs(p.patches[0]), (std::set<int>{0, 1, 2}));
  EXPECT_EQ(xs(p.patches[1]), (std::set<int>{3, 4, 5}));
  const int row_of_6 = 7, row_of_9 = 0;  // 9 is in the lower row, so 9 is kept and 6 left out
  EXPECT_EQ(xs(p.patches[2]), (std::set<int>{7, 8, 9}));
  EXPECT_EQ(p.patch_of[row_of_6], -1);
  EXPECT_EQ(p.patch_of[row_of_9], 2);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(p.tiles[static_cast<std::size_t>(k)].size(), 3u);
}

// Two sets of rows are apart when some axis separates their bounding boxes (one's maximum <= the other's
// minimum): what a kd split guarantees, and what overlapping balls would not give.
bool boxes_apart(const Cloud& c, const std::vector<Eigen::Index>& a, const std::vector<Eigen::Index>& b) {
  for (int axis = 0; axis < 3; ++axis) {
    float a_lo = std::numeric_limits<float>::max(), a_hi = -a_lo, b_lo = a_lo, b_hi = -a_lo;
    for (const auto r : a) a_lo = std::min(a_lo, c(r, axis)), a_hi = std::max(a_hi, c(r, axis));
    for (const auto r : b) b_lo = std::min(b_lo, c(r, axis)), b_hi = std::max(b_hi, c(r, axis));
    if (a_hi <= b_lo || b_hi <= a_lo) return true;
  }
  return false;
}

TEST(PatchPartition, ExactSizesDisjointAndSeparated) {
  const Cloud c = street_cloud(10000, 3);
  const auto p = partition_patches(c, 2048, 512);
  ASSERT_EQ(p.patches.size(), 4u);  // floor(10000 / 2048)
  std::vector<int> seen(10000, -1);
  for (std::size_t k = 0; k < p.patches.size(); ++k) {
    const auto& rows = p.patches[k];
    ASSERT_EQ(rows.size(), 2048u);
    EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
    for (const auto r : rows) {
      EXPECT_EQ(seen[static_cast<std::size_t>(r)], -1) << "row " << r << " in two patches";
      seen[static_cast<std::size_t>(r)] = static_cast<int>(k);
    }
    ASSERT_EQ(p.tiles[k].size(), 4u);
    std::vector<Eigen::Index> union_of_tiles;
    for (const auto& t : p.tiles[k]) {
      ASSERT_EQ(t.size(), 512u);
      union_of_tiles.insert(union_of_tiles.end(), t.begin(), t.end());
    }
    std::sort(union_of_tiles.begin(), union_of_tiles.end());
    EXPECT_EQ(union_of_tiles, rows) << "the tiles of patch " << k << " are not a partition of it";
    for (std::size_t a = 0; a < 4; ++a)
      for (std::size_t b = a + 1; b < 4; ++b) EXPECT_TRUE(boxes_apart(c, p.tiles[k][a], p.tiles[k][b])) << k << ": " << a << " " << b;
  }
  EXPECT_EQ(std::vector<int>(seen.begin(), seen.end()), p.patch_of);
  EXPECT_EQ(std::count(p.patch_of.begin(), p.patch_of.end(), -1), 10000 - 4 * 2048);
  for (std::size_t a = 0; a < 4; ++a)
    for (std::size_t b = a + 1; b < 4; ++b) EXPECT_TRUE(boxes_apart(c, p.patches[a], p.patches[b])) << a << " " << b;
  // the street is 40 m long: its four patches are cut across its length first, so none spans it
  for (const auto& rows : p.patches) {
    float lo = 1e9f, hi = -1e9f;
    for (const auto r : rows) lo = std::min(lo, c(r, 0)), hi = std::max(hi, c(r, 0));
    EXPECT_LT(hi - lo, 25.0f);
  }
}

TEST(PatchPartition, PatchOfNearestIsTheBruteForceNearest) {
  const Cloud low = street_cloud(3000, 5), other = street_cloud(4000, 6);
  const auto p = partition_patches(low, 1000, 250);
  const auto got = patch_of_nearest(low, p, other);
  ASSERT_EQ(got.size(), 4000u);
  for (Eigen::Index i = 0; i < other.rows(); ++i) {
    Eigen::Index best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < low.rows(); ++j) {
      const double d = (other.row(i).cast<double>() - low.row(j).cast<double>()).squaredNorm();
      if (d < best_d) best_d = d, best = j;
    }
    EXPECT_EQ(got[static_cast<std::size_t>(i)], p.patch_of[static_cast<std::size_t>(best)]) << "point " << i;
  }
  // the low points themselves fall in their own patch
  EXPECT_EQ(patch_of_nearest(low, p, low), p.patch_of);
}

TEST(PatchPartition, Errors) {
  const Cloud c = street_cloud(100, 1);
  EXPECT_THROW((void)partition_patches(c, 200, 100), std::runtime_error);  // fewer points than one patch
  EXPECT_THROW((void)partition_patches(c, 50, 20), std::invalid_argument);   // 50 is not a multiple of 20
  EXPECT_THROW((void)partition_patches(c, 50, 0), std::invalid_argument);
  Cloud bad = c;
  bad(3, 1) = std::numeric_limits<float>::quiet_NaN();
  try {
    (void)partition_patches(bad, 50, 50);
    FAIL() << "a NaN was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("partition_patches"), std::string::npos) << e.what();
  }
  const auto p = partition_patches(c, 50, 50);
  EXPECT_THROW((void)patch_of_nearest(street_cloud(99, 1), p, c), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar
