// fit_ring_ids: ring lines of a scan with arbitrary ids against lines computed by hand, and the two
// numberings' choice of the ring a ring with too few points borrows its beam-origin height from.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "pcdist/lidar/ring_fit.hpp"
#include "support/ringed_scan.hpp"

namespace pcdist::lidar {
namespace {

// Ring 0: z = 0.2 + 0.1 r at r = 5, 10, 15. Ring 6: z = 0.15 - 0.05 r at r = 4, 8, 12. Ring 5: one
// point (r = 10, z = 1): too few to fit, so h is borrowed and e = atan2(1 - h, 10). All on the x axis
// (r = x), interleaved so that the per-point index is checked.
using Scan = pcdist::testing::RingedScan;

Scan three_rings() {
  const std::vector<std::array<double, 3>> rows = {{4, -0.05, 6}, {5, 0.7, 0}, {10, 1.0, 5}, {10, 1.2, 0},
                                                   {8, -0.25, 6}, {15, 1.7, 0}, {12, -0.45, 6}};
  Scan s{Cloud(static_cast<Eigen::Index>(rows.size()), 3), {}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s.points.row(static_cast<Eigen::Index>(i)) << static_cast<float>(rows[i][0]), 0.0f, static_cast<float>(rows[i][1]);
    s.ring.push_back(static_cast<int>(rows[i][2]));
  }
  return s;
}

constexpr double kTol = 1e-5;  // float coordinates

TEST(FitRingIds, PresentIdsFitsTheLinesAndRenumbersAscending) {
  const Scan s = three_rings();
  const FittedRingIds f = fit_ring_ids(s.points, s.ring, RingNumbering::present_ids);
  EXPECT_EQ(f.ids, (std::vector<int>{0, 5, 6}));
  EXPECT_EQ(f.index, (std::vector<int>{2, 0, 1, 0, 2, 0, 2}));
  ASSERT_EQ(f.fits.size(), 3u);
  EXPECT_NEAR(f.fits[0].offset_m, 0.2, kTol);
  EXPECT_NEAR(f.fits[0].elevation_rad, std::atan(0.1), kTol);
  EXPECT_NEAR(f.fits[0].rms_m, 0.0, kTol);
  EXPECT_EQ(f.fits[0].points, 3);
  EXPECT_NEAR(f.fits[2].offset_m, 0.15, kTol);
  EXPECT_NEAR(f.fits[2].elevation_rad, std::atan(-0.05), kTol);
  EXPECT_EQ(f.fits[2].points, 3);
  // ring 5 is position 1: positions 0 (id 0) and 2 (id 6) are equally near, the lower one is taken
  EXPECT_NEAR(f.fits[1].offset_m, 0.2, kTol);
  EXPECT_NEAR(f.fits[1].elevation_rad, std::atan2(1.0 - 0.2, 10.0), kTol);
  EXPECT_NEAR(f.fits[1].rms_m, 0.0, kTol);
  EXPECT_EQ(f.fits[1].points, 1);
}

TEST(FitRingIds, ByIdKeepsEveryIdAndBorrowsFromTheNearestId) {
  const Scan s = three_rings();
  const FittedRingIds f = fit_ring_ids(s.points, s.ring, RingNumbering::by_id);
  EXPECT_EQ(f.ids, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(f.index, s.ring);
  ASSERT_EQ(f.fits.size(), 7u);
  EXPECT_NEAR(f.fits[0].offset_m, 0.2, kTol);
  EXPECT_NEAR(f.fits[0].elevation_rad, std::atan(0.1), kTol);
  EXPECT_NEAR(f.fits[6].offset_m, 0.15, kTol);
  EXPECT_NEAR(f.fits[6].elevation_rad, std::atan(-0.05), kTol);
  for (int id = 1; id <= 4; ++id) EXPECT_EQ(f.fits[static_cast<std::size_t>(id)].points, 0) << id;
  // id 5: id 6 is one id away, id 0 five: h = 0.15
  EXPECT_EQ(f.fits[5].points, 1);
  EXPECT_NEAR(f.fits[5].offset_m, 0.15, kTol);
  EXPECT_NEAR(f.fits[5].elevation_rad, std::atan2(1.0 - 0.15, 10.0), kTol);
}

TEST(FitRingIds, DenseIdsGiveFitRingsInBothNumberings) {
  Scan s = three_rings();
  for (int& r : s.ring) r = r == 0 ? 0 : (r == 5 ? 1 : 2);
  RingAssignment a;
  a.ring = s.ring;
  a.rings = 3;
  a.points = {3, 1, 3};
  const auto expected = fit_rings(s.points, a);
  for (const auto numbering : {RingNumbering::by_id, RingNumbering::present_ids}) {
    const auto f = fit_ring_ids(s.points, s.ring, numbering);
    ASSERT_EQ(f.fits.size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(f.fits[k].elevation_rad, expected[k].elevation_rad);
      EXPECT_EQ(f.fits[k].offset_m, expected[k].offset_m);
      EXPECT_EQ(f.fits[k].points, expected[k].points);
    }
  }
}

TEST(FitRingIds, RejectsMismatchedSizesAndNegativeIds) {
  const Scan s = three_rings();
  std::vector<int> short_ids(s.ring.begin(), s.ring.end() - 1);
  EXPECT_THROW((void)fit_ring_ids(s.points, short_ids, RingNumbering::by_id), std::invalid_argument);
  std::vector<int> negative = s.ring;
  negative[3] = -1;
  EXPECT_THROW((void)fit_ring_ids(s.points, negative, RingNumbering::present_ids), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar
