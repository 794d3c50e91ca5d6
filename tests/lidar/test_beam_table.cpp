// Beam tables: sizes, ranges, ordering, lookup, validation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pcdist/lidar/beam_table.hpp"
#include "support/angles.hpp"

namespace pcdist::lidar {
namespace {
using pcdist::testing::kDeg;

TEST(BeamTable, Hdl64MatchesTheDesignTable) {
  const BeamTable t = hdl64();
  ASSERT_EQ(t.beams(), 64);
  EXPECT_EQ(t.columns, 2048);
  EXPECT_NEAR(t.elevation_rad[0], 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(t.elevation_rad[31], -8.33 * kDeg, 1e-12);
  EXPECT_NEAR(t.elevation_rad[32], -8.83 * kDeg, 1e-12);
  EXPECT_NEAR(t.elevation_rad[63], -24.33 * kDeg, 1e-12);
  EXPECT_NEAR(t.elevation_rad[0] - t.elevation_rad[1], kDeg / 3, 0.002 * kDeg);
  EXPECT_NEAR(t.elevation_rad[40] - t.elevation_rad[41], 0.5 * kDeg, 1e-9);
  EXPECT_NO_THROW(validate_beam_table(t));
}

TEST(BeamTable, Waymo64) {
  const BeamTable t = waymo64();
  ASSERT_EQ(t.beams(), 64);
  EXPECT_EQ(t.columns, 2650);
  EXPECT_NEAR(t.elevation_rad.front(), 2.4 * kDeg, 1e-12);
  EXPECT_NEAR(t.elevation_rad.back(), -17.6 * kDeg, 1e-12);
  EXPECT_EQ(beam_table_by_name("waymo64").name, "waymo64");
  EXPECT_THROW(beam_table_by_name("vlp16"), std::invalid_argument);
}

TEST(BeamTable, Hdl32IsItsSensorsTable) {
  const BeamTable t = beam_table_by_name("hdl32");
  const SensorModel s = hdl32_sensor();
  EXPECT_EQ(t.name, "hdl32");
  EXPECT_EQ(t.elevation_rad, s.elevation_rad);
  EXPECT_EQ(t.columns, 1080);
  EXPECT_DOUBLE_EQ(t.mount_height_m, 1.84);
  EXPECT_DOUBLE_EQ(t.max_range_m, 100.0);
  EXPECT_NO_THROW(validate_beam_table(t));
}

TEST(BeamTable, NearestBeam) {
  const BeamTable t = hdl64();
  for (int b = 0; b < 64; ++b) EXPECT_EQ(nearest_beam(t, t.elevation_rad[b] + 1e-6), b);
  EXPECT_EQ(nearest_beam(t, 1.0), 0);
  EXPECT_EQ(nearest_beam(t, -1.0), 63);
}

TEST(BeamTable, ValidationRejectsBadTables) {
  BeamTable t = hdl64();
  std::swap(t.elevation_rad[3], t.elevation_rad[4]);
  EXPECT_THROW(validate_beam_table(t), std::invalid_argument);
  EXPECT_THROW(validate_beam_table(BeamTable{.name = "empty"}), std::invalid_argument);
  t = hdl64();
  t.columns = 0;
  EXPECT_THROW(validate_beam_table(t), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar
