// Ring assignment: synthetic scans on known beams (with beam-origin offsets, a cropped sector,
// absent rings, lost order) and the eight real KITTI scans when present.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <numeric>
#include <random>
#include <string>

#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "support/kitti.hpp"
#include "support/angles.hpp"

namespace pcdist::lidar {
namespace {
constexpr double kPi = std::numbers::pi;
using pcdist::testing::kDeg;

/// A KITTI-like cropped scan in firing order: beams `first..last` of the table, each swept from
/// azimuth 0 up to +40 deg then from -40 deg back to 0 (the scan starts facing forward), hitting
/// walls at random ranges (5..60 m); beam origins `offset` above the frame origin.
/// truth[i] = beam of point i.
Cloud synthetic_scan(const BeamTable& t, int first, int last, std::vector<int>& truth, std::uint64_t seed,
                     double offset_upper = 0.2, double offset_lower = 0.12, const std::vector<int>& absent = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> range(5.0, 60.0);
  std::vector<std::array<double, 3>> pts;
  truth.clear();
  for (int b = first; b <= last; ++b) {
    if (std::find(absent.begin(), absent.end(), b) != absent.end()) continue;
    const double h = b < 32 ? offset_upper : offset_lower;
    double r = range(rng);
    for (int s = 0; s < 2048; ++s) {
      double az = s * 2 * kPi / 2048;  // [0, 2 pi): sweep from the front
      if (az > 40 * kDeg && az < 2 * kPi - 40 * kDeg) continue;
      if (s % 37 == 0) r = range(rng);  // a new wall now and then
      if (az > kPi) az -= 2 * kPi;
      const double z = h + r * std::tan(t.elevation_rad[b]);
      pts.push_back({r * std::cos(az), r * std::sin(az), z});
      truth.push_back(b);
    }
  }
  Cloud c(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int k = 0; k < 3; ++k) c(static_cast<Eigen::Index>(i), k) = static_cast<float>(pts[i][k]);
  return c;
}

TEST(Rings, FiringOrderFindsEverySyntheticRing) {
  std::vector<int> truth;
  const Cloud scan = synthetic_scan(hdl64(), 0, 45, truth, 1, 0.2, 0.12, {7, 20});
  const auto r = rings_from_firing_order(scan);
  ASSERT_EQ(r.rings, 44);  // 46 beams, two absent
  // ring k is the k-th present beam
  std::vector<int> present;
  for (int b = 0; b <= 45; ++b)
    if (b != 7 && b != 20) present.push_back(b);
  for (std::size_t i = 0; i < truth.size(); ++i) ASSERT_EQ(present[r.ring[i]], truth[i]) << i;
  // with atan2's seam at the back, every ring would split at +-40 deg: one more segment
  const auto wrong = rings_from_firing_order(scan, {.start_azimuth_rad = kPi});
  EXPECT_EQ(wrong.rings, 45);
}

TEST(Rings, MatchedToBeamsAndElevationBinningRecoversThemWithoutOrder) {
  std::vector<int> truth;
  const BeamTable t = hdl64();
  const Cloud scan = synthetic_scan(t, 0, 45, truth, 2, 0.2, 0.12, {11});
  const auto order = with_beams(scan, rings_from_firing_order(scan), t);
  for (std::size_t i = 0; i < truth.size(); ++i) ASSERT_EQ(order.beam[order.ring[i]], truth[i]);

  // shuffle: the order is lost
  std::vector<Eigen::Index> perm(static_cast<std::size_t>(scan.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(3));
  Cloud shuffled(scan.rows(), 3);
  for (Eigen::Index i = 0; i < scan.rows(); ++i) shuffled.row(i) = scan.row(perm[i]);
  const auto elev = rings_from_elevation(shuffled, t);
  EXPECT_EQ(elev.rings, 45);
  Eigen::Index same = 0;
  for (Eigen::Index i = 0; i < scan.rows(); ++i) same += elev.beam[elev.ring[i]] == truth[perm[i]];
  EXPECT_GE(static_cast<double>(same) / static_cast<double>(scan.rows()), 0.999);
  // naive binning in the sensor frame is far worse: the 0.2 m beam origins shift near points by beams
  const auto naive = rings_from_elevation(shuffled, t, {.calibrate = false});
  Eigen::Index naive_same = 0;
  for (Eigen::Index i = 0; i < scan.rows(); ++i) naive_same += naive.ring[i] == truth[perm[i]];
  EXPECT_LT(naive_same, same);
}

TEST(Rings, AgreementCountsBeamsAndPartitions) {
  RingAssignment a{.ring = {0, 0, 1, 1}, .rings = 2, .points = {2, 2}, .beam = {4, 5}};
  RingAssignment b{.ring = {1, 1, 0, 1}, .rings = 2, .points = {1, 3}, .beam = {5, 4}};
  const auto g = ring_agreement(a, b);
  EXPECT_EQ(g.same_beam, 3);
  EXPECT_DOUBLE_EQ(g.beam_fraction, 0.75);
  EXPECT_DOUBLE_EQ(g.partition_fraction, 0.75);
  b.ring.pop_back();
  EXPECT_THROW(ring_agreement(a, b), std::invalid_argument);
}

TEST(Rings, ErrorsAndRingColumn) {
  EXPECT_THROW(rings_from_firing_order(Cloud(0, 3)), std::invalid_argument);
  Cloud c(2, 3);
  c << 1, 0, 0, std::nanf(""), 0, 0;
  EXPECT_THROW(rings_from_firing_order(c), std::invalid_argument);
  EXPECT_THROW(rings_from_elevation(c, hdl64()), std::invalid_argument);
  EXPECT_THROW(match_rings_to_beams(std::vector<double>(65, 0.0), hdl64()), std::invalid_argument);
  Eigen::MatrixXf extras(3, 2);
  extras << 0.5f, 3, 0.5f, 0, 0.5f, 1;
  const auto r = rings_from_column(extras, {"reflectance", "ring"});
  EXPECT_EQ(r.rings, 4);
  EXPECT_EQ(r.ring, (std::vector<int>{3, 0, 1}));
  extras(1, 1) = -1;
  EXPECT_THROW(rings_from_column(extras, {"reflectance", "ring"}), std::runtime_error);
  EXPECT_EQ(rings_from_column(extras, {"a", "b"}).rings, 0);
  EXPECT_THROW(parse_ring_source("sideways"), std::invalid_argument);
}

// Real scans: firing order finds 46-47 rings (of 64; the front crop hides the lowest beams),
// every ring is a line z = h + r tan(e) (rms < 2 cm; typically 0.3 mm), and calibrated elevation binning puts at least
// 99.9% of the points on the same beam (measured: >= 0.9999 on each scan; the threshold leaves
// room for a few boundary points, naive sensor-frame binning reaches only 2-21%).
TEST(Rings, RealKittiScansOrderAndElevationAgree) {
  const auto dir = pcdist::testing::kitti_dir();
  PCDIST_REQUIRE_KITTI("000000.bin", "000001.bin", "000002.bin", "000003.bin", "000004.bin", "000005.bin",
                       "000006.bin", "000007.bin");
  for (int f = 0; f < 8; ++f) {
    const auto path = dir / (std::string("00000") + std::to_string(f) + ".bin");
    const Cloud scan = read_cloud(path);
    const auto order = with_beams(scan, rings_from_firing_order(scan), hdl64());
    EXPECT_GE(order.rings, 40) << path;
    EXPECT_LE(order.rings, 64) << path;
    // top visible beam first, consecutive beams (the real scans miss only the lowest beams)
    EXPECT_EQ(order.beam.front(), 0) << path;
    const auto fits = fit_rings(scan, order);
    for (int k = 0; k < order.rings; ++k)
      if (fits[k].points >= 50) {
        EXPECT_LT(fits[k].rms_m, 0.02) << path << " ring " << k;
      }
    const auto elev = rings_from_elevation(scan, hdl64());
    const auto agree = ring_agreement(order, elev);
    EXPECT_GE(agree.beam_fraction, 0.999) << path;
    EXPECT_NEAR(elev.rings, order.rings, 1) << path;
  }
}

}  // namespace
}  // namespace pcdist::lidar
