#include "pcdist/evaluate/patch_regions.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

TEST(PatchRegions, BallOfTheRequestedSizeMinusTheBorderBand) {
  // points on a line x = 0, 1, ..., 99 (ring = x % 2); prediction = the same points shifted by 0.25
  Cloud truth(100, 3), pred(100, 3);
  std::vector<int> ring(100);
  for (int i = 0; i < 100; ++i) {
    truth.row(i) << float(i), 0.f, 0.f;
    pred.row(i) << float(i) + 0.25f, 0.f, 0.f;
    ring[static_cast<std::size_t>(i)] = i % 2;
  }
  const auto split = split_by_parity(ring, lidar::KeepRings::even);
  const auto regions = patch_regions(pred, truth, split, 4, 21, 2.0, 7);
  ASSERT_EQ(regions.size(), 4u);
  for (const auto& r : regions) {
    EXPECT_EQ(ring[static_cast<std::size_t>(r.centre_index)] % 2, 0);  // centred on a kept-ring point
    // brute force: the 21st smallest distance from the centre
    std::vector<double> d;
    for (int i = 0; i < 100; ++i) d.push_back(std::abs(double(i) - r.centre.x()));
    std::sort(d.begin(), d.end());
    EXPECT_DOUBLE_EQ(r.radius_m, d[20]);
    for (int i = 0; i < 100; ++i) {
      EXPECT_EQ(bool(r.truth_scored[i]), std::abs(double(i) - r.centre.x()) < r.radius_m - 2.0);
      EXPECT_EQ(bool(r.prediction_scored[i]), std::abs(double(pred(i, 0)) - r.centre.x()) < r.radius_m - 2.0);
    }
  }
  EXPECT_EQ(patch_regions(pred, truth, split, 4, 21, 2.0, 7)[2].centre_index, regions[2].centre_index);
}

TEST(PatchRegions, BadInput) {
  Cloud truth(3, 3);
  truth << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  const auto split = split_by_parity({0, 1, 0}, lidar::KeepRings::even);
  EXPECT_THROW(patch_regions(truth, truth, split, 0, 2, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(patch_regions(truth, truth, split, 1, 0, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(patch_regions(truth, truth, split, 1, 2, -1.0, 0), std::invalid_argument);
  EXPECT_THROW(patch_regions(truth, truth, split, 1, 2, 50.0, 0), std::invalid_argument);  // margin >= R
  const auto all_dropped = split_by_parity({1, 1, 1}, lidar::KeepRings::even);
  EXPECT_THROW(patch_regions(truth, truth, all_dropped, 1, 2, 0.1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate
