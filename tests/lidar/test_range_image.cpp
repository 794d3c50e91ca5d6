// Range image: placement, collisions (nearer point kept), exact round trip, sector, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "pcdist/lidar/range_image.hpp"

namespace pcdist::lidar {
namespace {

TEST(RangeImage, RoundTripReturnsTheOriginalPointsBitForBit) {
  // 8 rows x 64 columns, one point per cell at odd ranges
  const int H = 8, W = 64;
  Cloud c(H * W, 3);
  std::vector<int> rows;
  for (int r = 0; r < H; ++r)
    for (int k = 0; k < W; ++k) {
      const double az = std::numbers::pi - (k + 0.5) * 2 * std::numbers::pi / W;
      const float range = 3.1f + 0.37f * static_cast<float>(r * W + k % 7);
      c.row(r * W + k) << range * static_cast<float>(std::cos(az)), range * static_cast<float>(std::sin(az)), -0.1f * static_cast<float>(r);
      rows.push_back(r);
    }
  const auto img = rasterize(c, rows, {.height = H, .width = W});
  EXPECT_EQ(img.collisions, 0);
  EXPECT_EQ(img.hits(), H * W);
  for (int r = 0; r < H; ++r)
    for (int k = 0; k < W; ++k) EXPECT_EQ(img.at(r, k), r * W + k) << r << " " << k;  // column 0 = largest azimuth
  const Cloud back = to_cloud(img, c);
  ASSERT_EQ(back.rows(), c.rows());
  EXPECT_EQ(std::memcmp(back.data(), c.data(), sizeof(float) * 3 * c.rows()), 0);
}

TEST(RangeImage, CollisionKeepsTheNearerPointAndCounts) {
  Cloud c(3, 3);
  c << 10, -0.01f, 0, 5, -0.005f, 0, 7, -0.007f, 0;  // same cell (row 2, azimuth -0.001)
  const auto img = rasterize(c, {2, 2, 2}, {.height = 4, .width = 16});
  EXPECT_EQ(img.collisions, 2);
  EXPECT_EQ(img.hits(), 1);
  EXPECT_EQ(kept_indices(img), (std::vector<Eigen::Index>{1}));
  EXPECT_NEAR(img.range[2 * 16 + 8], 5.0f, 1e-4f);
}

TEST(RangeImage, SectorDropsOutsidePointsAndErrorsAreClear) {
  Cloud c(2, 3);
  c << 1, 0, 0, -1, 0, 0;  // azimuth 0 and pi
  const auto img = rasterize(c, {0, 0}, {.height = 1, .width = 10, .azimuth_min_rad = -0.7, .azimuth_max_rad = 0.7});
  EXPECT_EQ(img.outside, 1);
  EXPECT_EQ(img.hits(), 1);
  EXPECT_THROW(rasterize(c, {0}, {}), std::invalid_argument);
  EXPECT_THROW(rasterize(c, {0, 64}, {}), std::invalid_argument);
  EXPECT_THROW(rasterize(c, {0, 0}, {.height = 0}), std::invalid_argument);
  EXPECT_THROW(rasterize(c, {0, 0}, {.azimuth_min_rad = 1, .azimuth_max_rad = 1}), std::invalid_argument);
  EXPECT_THROW(rasterize(Cloud(0, 3), {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar
