// Patches: determinism, alignment (low = kept-ring part of full, all points of the scan),
// normalisation, sizes, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "pcdist/lidar/patches.hpp"
#include "support/clouds.hpp"
#include "support/ringed_scan.hpp"

namespace pcdist::lidar {
namespace {

using Scan = pcdist::testing::RingedScan;

Scan ring_scan(int rings, int per_ring) {  // rings of a lidar on flat ground
  Scan s;
  s.points.resize(rings * per_ring, 3);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < per_ring; ++k) {
      const double az = -0.7 + 1.4 * k / per_ring, range = 6.0 + 0.8 * r;
      s.points.row(r * per_ring + k) << static_cast<float>(range * std::cos(az)), static_cast<float>(range * std::sin(az)), -1.73f;
      s.ring.push_back(r);
    }
  return s;
}

TEST(Patches, SameSeedSamePatchesOtherSeedOthers) {
  const Scan s = ring_scan(40, 400);
  const auto a = extract_patches(s.points, s.ring, {.points = 512, .seed = 7}, 4);
  const auto b = extract_patches(s.points, s.ring, {.points = 512, .seed = 7}, 4);
  const auto c = extract_patches(s.points, s.ring, {.points = 512, .seed = 8}, 4);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(a[k].full_index, b[k].full_index);
    EXPECT_TRUE((a[k].full.array() == b[k].full.array()).all());
    EXPECT_EQ(a[k].centre, b[k].centre);
  }
  int differ = 0;
  for (int k = 0; k < 4; ++k) differ += a[k].centre_index != c[k].centre_index;
  EXPECT_GT(differ, 0);
}

TEST(Patches, PairsAreAlignedAndNormalised) {
  const Scan s = ring_scan(40, 400);
  for (const Eigen::Index n : {512, 1024, 2048}) {
    for (const auto keep : {KeepRings::even, KeepRings::odd}) {
      const auto p = extract_patch(s.points, s.ring, {.points = n, .keep = keep, .seed = 3}, 1);
      ASSERT_EQ(p.low.rows(), n);
      ASSERT_EQ(p.full.rows(), 2 * n);
      EXPECT_TRUE(is_kept(s.ring[p.centre_index], keep));
      std::set<Eigen::Index> full(p.full_index.begin(), p.full_index.end());
      EXPECT_EQ(full.size(), static_cast<std::size_t>(2 * n));  // distinct scan points
      Eigen::Index kept_in_full = 0;
      for (const auto i : p.full_index) kept_in_full += is_kept(s.ring[i], keep);
      EXPECT_EQ(kept_in_full, n);
      for (Eigen::Index r = 0; r < n; ++r) {
        const auto i = p.low_index[static_cast<std::size_t>(r)];
        EXPECT_TRUE(is_kept(s.ring[i], keep));               // never a dropped ring
        EXPECT_TRUE(full.count(i));                          // inside the full patch
        EXPECT_TRUE((p.low.row(r).array() == s.points.row(i).array()).all());  // a scan point, same floats
        EXPECT_LE((p.low.row(r) - s.points.row(p.centre_index)).norm(), p.low_radius + 1e-4);
      }
      // centre / scale recorded: the normalised full patch has mean 0 and max norm 1
      const Cloud nf = normalized(p.full, p);
      EXPECT_NEAR(nf.cast<double>().colwise().mean().norm(), 0.0, 1e-5);
      EXPECT_NEAR(nf.rowwise().norm().maxCoeff(), 1.0, 1e-5);
      // both parts cover about the same region
      EXPECT_NEAR(p.low_radius / p.dropped_radius, 1.0, 0.25);
    }
  }
}

TEST(Patches, TooFewPointsFailsClearly) {
  const Scan s = ring_scan(4, 100);  // 200 kept, 200 dropped
  try {
    extract_patch(s.points, s.ring, {.points = 512}, 0);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("needs 512 points on kept rings"), std::string::npos) << e.what();
  }
  EXPECT_THROW(extract_patch(s.points, std::vector<int>(3, 0), {.points = 8}, 0), std::invalid_argument);
  EXPECT_THROW(extract_patch(s.points, s.ring, {.points = 0}, 0), std::invalid_argument);
  EXPECT_THROW(extract_patches(s.points, s.ring, {.points = 8}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar
