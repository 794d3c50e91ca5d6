// Decimation: exactly the even (odd) rings, a strict subset with identical values, ring column; every fourth ring.
#include <gtest/gtest.h>

#include <map>

#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/sensor.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "support/clouds.hpp"

namespace pcdist::lidar {
namespace {

PointFile file_with_rings(std::vector<int>& ring) {
  PointFile f;
  f.points = testing::uniform_cloud(300, 4, 10.0f);
  f.extra_names = {"reflectance", "ring"};
  f.extras.resize(300, 2);
  ring.clear();
  for (int i = 0; i < 300; ++i) {
    ring.push_back((i / 10) % 13);
    f.extras(i, 0) = 0.01f * static_cast<float>(i);
    f.extras(i, 1) = 99;  // replaced by the ring ids given
  }
  return f;
}

TEST(Decimation, KeepsExactlyTheEvenRingsAsAStrictSubset) {
  std::vector<int> ring;
  const PointFile f = file_with_rings(ring);
  for (const auto keep : {KeepRings::even, KeepRings::odd}) {
    const PointFile d = decimate(f, ring, keep);
    const auto idx = decimate_indices(ring, keep);
    ASSERT_EQ(d.points.rows(), static_cast<Eigen::Index>(idx.size()));
    EXPECT_LT(d.points.rows(), f.points.rows());
    EXPECT_EQ(d.extra_names, (std::vector<std::string>{"reflectance", "ring"}));
    Eigen::Index expected = 0;
    for (const int r : ring) expected += (r % 2 == 0) == (keep == KeepRings::even);
    EXPECT_EQ(d.points.rows(), expected);
    for (Eigen::Index k = 0; k < d.points.rows(); ++k) {
      const auto i = idx[static_cast<std::size_t>(k)];
      EXPECT_TRUE((d.points.row(k).array() == f.points.row(i).array()).all());
      EXPECT_EQ(d.extras(k, 0), f.extras(i, 0));
      EXPECT_EQ(d.extras(k, 1), static_cast<float>(ring[static_cast<std::size_t>(i)]));
      EXPECT_TRUE(is_kept(ring[static_cast<std::size_t>(i)], keep));
      if (k > 0) {
        EXPECT_LT(idx[static_cast<std::size_t>(k - 1)], i);  // original order
      }
    }
  }
}

TEST(Decimation, Errors) {
  std::vector<int> ring;
  const PointFile f = file_with_rings(ring);
  EXPECT_THROW(decimate(f, std::vector<int>(3, 0), KeepRings::even), std::invalid_argument);
  EXPECT_THROW(decimate(f, std::vector<int>(300, 1), KeepRings::even), std::runtime_error);
  ring[5] = -1;
  EXPECT_THROW(decimate(f, ring, KeepRings::even), std::invalid_argument);
  EXPECT_THROW(parse_keep_rings("all"), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar

namespace pcdist::lidar {
namespace {

// 4x on a simulated HDL-32E-like scan (32 beams, 90 columns to stay fast): the kept ring ids are 0, 4, ..., 28
// (--keep even) or 1, 5, ..., 29 (odd), every point of those rings and none of the others.
TEST(Decimation, FactorFourKeepsEveryFourthRingOfASimulatedScan) {
  SensorModel sensor = hdl32_sensor();
  sensor.columns = 90;
  const Scan scan = simulate_street(sensor, 7);
  const PointFile f = scan.to_point_file();
  std::map<int, Eigen::Index> per_ring;
  for (const int r : scan.ring) ++per_ring[r];
  ASSERT_EQ(per_ring.size(), 32u);
  for (const auto& [keep, first] : {std::pair{KeepRings::even, 0}, std::pair{KeepRings::odd, 1}}) {
    const PointFile d = decimate(f, scan.ring, keep, 4);
    std::map<int, Eigen::Index> kept;
    for (Eigen::Index k = 0; k < d.points.rows(); ++k) ++kept[static_cast<int>(d.extras(k, d.extras.cols() - 1))];
    std::map<int, Eigen::Index> expected;
    for (int r = first; r < 32; r += 4) expected[r] = per_ring[r];  // 8 rings: first, first + 4, ..., first + 28
    EXPECT_EQ(kept, expected);
    EXPECT_EQ(kept.size(), 8u);
  }
  // factor 2 through the new parameter is the old call
  EXPECT_EQ(decimate_indices(scan.ring, KeepRings::odd, 2), decimate_indices(scan.ring, KeepRings::odd));
  EXPECT_THROW((void)decimate_indices(scan.ring, KeepRings::even, 3), std::invalid_argument);
  EXPECT_TRUE(is_kept(8, KeepRings::even, 8));
  EXPECT_FALSE(is_kept(4, KeepRings::even, 8));
  EXPECT_TRUE(is_kept(9, KeepRings::odd, 8));
}

}  // namespace
}  // namespace pcdist::lidar
