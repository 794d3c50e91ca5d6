#include "pcdist/evaluate/ring_split.hpp"

#include <gtest/gtest.h>

namespace pcdist::evaluate {
namespace {

TEST(RingSplit, ParityMatchesDecimate) {
  const std::vector<int> ring{0, 0, 1, 2, 3, 3, 3};
  const auto s = split_by_parity(ring, lidar::KeepRings::even);
  EXPECT_EQ(s.point_dropped, (std::vector<char>{0, 0, 1, 0, 1, 1, 1}));
  EXPECT_EQ(s.kept_rings, 2);
  EXPECT_EQ(s.dropped_rings, 2);
  EXPECT_EQ(s.kept_points, 3);
  EXPECT_EQ(s.dropped_points, 4);
  const auto odd = split_by_parity(ring, lidar::KeepRings::odd);
  EXPECT_EQ(odd.point_dropped, (std::vector<char>{1, 1, 0, 1, 0, 0, 0}));
}

TEST(RingSplit, FromTheLowInputByExactCoordinates) {
  // rings 0 and 2 are in the input (ring 2 only half: still kept), ring 1 is not
  Cloud truth(6, 3), low(3, 3);
  truth << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 3, 0, 0, 4;
  const std::vector<int> ring{0, 0, 1, 1, 2, 2};
  low << 0, 0, 0, 1, 0, 0, 0, 0, 3;
  const auto s = split_by_low(truth, ring, low);
  EXPECT_EQ(s.ring_kept, (std::vector<char>{1, 0, 1}));
  EXPECT_EQ(s.point_dropped, (std::vector<char>{0, 0, 1, 1, 0, 0}));
  EXPECT_STREQ(s.method, "low");
}

TEST(RingSplit, UnrelatedLowInputIsAnError) {
  Cloud truth(2, 3), low(1, 3);
  truth << 0, 0, 0, 1, 1, 1;
  low << 0.5f, 0.5f, 0.5f;
  EXPECT_THROW(split_by_low(truth, {0, 1}, low), std::runtime_error);
  EXPECT_THROW(split_by_low(truth, {0}, low), std::invalid_argument);
  EXPECT_THROW(split_by_parity({0, -1}, lidar::KeepRings::even), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate

namespace pcdist::evaluate {
namespace {

TEST(RingSplit, FactorFourKeepsRingIdsZeroModFour) {
  const std::vector<int> ring{0, 1, 2, 3, 4, 5, 8, 8, 9};
  const auto s = split_by_parity(ring, lidar::KeepRings::even, 4);
  EXPECT_EQ(s.point_dropped, (std::vector<char>{0, 1, 1, 1, 0, 1, 0, 0, 1}));
  EXPECT_EQ(s.kept_rings, 3);     // 0, 4, 8
  EXPECT_EQ(s.dropped_rings, 5);  // 1, 2, 3, 5, 9
  const auto odd = split_by_parity(ring, lidar::KeepRings::odd, 4);
  EXPECT_EQ(odd.point_dropped, (std::vector<char>{1, 0, 1, 1, 1, 0, 1, 1, 0}));  // 1, 5, 9 kept
  EXPECT_THROW(split_by_parity(ring, lidar::KeepRings::even, 5), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::evaluate
