// Decimation: exactly the even (odd) rings, a strict subset with identical values, ring column.
#include <gtest/gtest.h>

#include "pcdist/lidar/decimation.hpp"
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
