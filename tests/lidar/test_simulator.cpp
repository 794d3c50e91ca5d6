// The simulator: beam elevations, ground-ring ranges, determinism, firing order and extras.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "pcdist/lidar/rings.hpp"
#include "pcdist/lidar/simulator.hpp"

namespace pcdist::lidar {
namespace {

TEST(Simulator, ReturnedElevationsEqualTheBeamTable) {
  const SensorModel s = hdl64_sensor();
  const Scan scan = simulate_street(s, 3);
  ASSERT_GT(scan.points.rows(), 50000);
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    const double x = scan.points(i, 0), y = scan.points(i, 1), z = scan.points(i, 2);
    const double e = std::atan2(z, std::hypot(x, y));
    ASSERT_NEAR(e, s.elevation_rad[static_cast<std::size_t>(scan.ring[static_cast<std::size_t>(i)])], 1e-5) << i;
  }
}

TEST(Simulator, GroundRingsOfAFlatSceneAtHOverTanElevation) {
  SensorModel s = hdl64_sensor();
  const Scan scan = simulate(s, flat_scene(), {.seed = 1, .noise = false, .dropout = false});
  std::map<int, int> per_ring;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i) {
    const int b = scan.ring[static_cast<std::size_t>(i)];
    ++per_ring[b];
    const double expected = s.mount_height_m / std::tan(-s.elevation_rad[static_cast<std::size_t>(b)]);
    ASSERT_NEAR(std::hypot(scan.points(i, 0), scan.points(i, 1)), expected, 1e-3 * expected) << "beam " << b;
    ASSERT_NEAR(scan.points(i, 2), -s.mount_height_m, 1e-4);
  }
  // beams pointing up or whose ground hit lies beyond max range return nothing; the others all columns
  for (int b = 0; b < s.beams(); ++b) {
    const double e = s.elevation_rad[static_cast<std::size_t>(b)];
    const bool hits = e < 0 && s.mount_height_m / std::sin(-e) <= s.max_range_m;
    EXPECT_EQ(per_ring[b], hits ? s.columns : 0) << b;
    EXPECT_EQ(scan.no_returns_per_ring[static_cast<std::size_t>(b)], hits ? 0 : s.columns) << b;
  }
  EXPECT_EQ(scan.no_returns + static_cast<std::size_t>(scan.points.rows()), scan.rays);
}

TEST(Simulator, NoiseHasTheConfiguredSpread) {
  const SensorModel s = hdl64_sensor();
  const Scan exact = simulate(s, flat_scene(), {.seed = 4, .noise = false, .dropout = false});
  const Scan noisy = simulate(s, flat_scene(), {.seed = 4, .noise = true, .dropout = false});
  ASSERT_EQ(exact.points.rows(), noisy.points.rows());
  double sum2 = 0;
  for (Eigen::Index i = 0; i < exact.points.rows(); ++i) {
    const double d = noisy.points.row(i).cast<double>().norm() - exact.points.row(i).cast<double>().norm();
    sum2 += d * d;
  }
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(exact.points.rows())), s.range_noise_m, 0.1 * s.range_noise_m);
}

TEST(Simulator, SameSeedSameScanOtherSeedOtherScene) {
  const SensorModel s = hdl64_sensor();
  const Scan a = simulate_street(s, 11), b = simulate_street(s, 11), c = simulate_street(s, 12);
  ASSERT_EQ(a.points.rows(), b.points.rows());
  EXPECT_TRUE(a.points == b.points);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.column, b.column);
  EXPECT_TRUE(a.points.rows() != c.points.rows() || !(a.points == c.points));
}

TEST(Simulator, FiringOrderAndExtrasAreConsistent) {
  const SensorModel s = hdl64_sensor();
  const Scan scan = simulate_street(s, 5);
  const auto n = static_cast<std::size_t>(scan.points.rows());
  ASSERT_EQ(scan.ring.size(), n);
  ASSERT_EQ(scan.column.size(), n);
  ASSERT_EQ(scan.intensity.size(), n);
  std::size_t sum_missing = 0;
  for (const int m : scan.no_returns_per_ring) sum_missing += static_cast<std::size_t>(m);
  EXPECT_EQ(sum_missing, scan.no_returns);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {  // ring by ring, columns increasing within a ring
      ASSERT_TRUE(scan.ring[i] > scan.ring[i - 1] || (scan.ring[i] == scan.ring[i - 1] && scan.column[i] > scan.column[i - 1]));
    }
    const double az = std::atan2(scan.points(static_cast<Eigen::Index>(i), 1), scan.points(static_cast<Eigen::Index>(i), 0));
    ASSERT_NEAR(std::remainder(az - s.azimuth_of_column(scan.column[i]), 2 * M_PI), 0.0, 1e-5);
    ASSERT_GE(scan.intensity[i], 0.0f);
    ASSERT_LE(scan.intensity[i], 1.0f);
    const float r = scan.points.row(static_cast<Eigen::Index>(i)).norm();
    ASSERT_GT(r, s.min_range_m);
    ASSERT_LE(r, s.max_range_m + 1e-3);
  }
  const PointFile f = scan.to_point_file();
  ASSERT_EQ(f.extra_names, (std::vector<std::string>{"intensity", "ring", "column"}));
  EXPECT_EQ(f.extras(10, 1), static_cast<float>(scan.ring[10]));
  EXPECT_EQ(f.extras(10, 2), static_cast<float>(scan.column[10]));
  EXPECT_EQ(scan.to_point_file(true).extras.cols(), 1);
}

TEST(Simulator, StreetScanLooksLikeAStreet) {
  // some sky in the top beams, nearly full lower beams, points from buildings above the sensor
  const SensorModel s = hdl64_sensor();
  const Scan scan = simulate_street(s, 2);
  EXPECT_GT(scan.no_returns_per_ring[0], s.columns / 40);
  EXPECT_LT(scan.no_returns_per_ring[50], s.columns / 20);
  EXPECT_GT((scan.points.col(2).array() > 0.5f).count(), 1000);
}

TEST(Simulator, WaymoSensorRespectsItsRange) {
  const SensorModel s = waymo64_sensor();
  const Scan scan = simulate_street(s, 2);
  EXPECT_EQ(scan.rays, 64u * 2650u);
  EXPECT_LE(scan.points.rowwise().norm().maxCoeff(), 75.0f + 1e-3f);
}

TEST(Simulator, Hdl32ScanHasItsRingsInFiringOrder) {
  // 32 rings of at most 1080 returns; the rings found from the point order are the simulator's beams
  const SensorModel s = hdl32_sensor();
  const Scan scan = simulate_street(s, 3);
  EXPECT_EQ(scan.rays, 32u * 1080u);
  EXPECT_LE(scan.points.rowwise().norm().maxCoeff(), 100.0f + 1e-3f);
  const RingAssignment rings = assign_rings(scan.to_point_file(true), RingSource::firing_order, beam_table_of(s));
  // oracle: the simulator's beam of each point, numbered among the beams that returned anything
  const std::set<int> beams(scan.ring.begin(), scan.ring.end());
  EXPECT_GE(beams.size(), 28u);  // a few top beams may see only sky
  std::map<int, int> rank;
  for (int b : beams) rank.emplace(b, static_cast<int>(rank.size()));
  std::vector<int> expected;
  for (int b : scan.ring) expected.push_back(rank.at(b));
  EXPECT_EQ(rings.ring, expected);
}

}  // namespace
}  // namespace pcdist::lidar
