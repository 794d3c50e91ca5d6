// Sensor models: the HDL-64E two-block layout, the Waymo-like table, names and validation.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pcdist/lidar/sensor.hpp"
#include "support/angles.hpp"

namespace pcdist::lidar {
namespace {

using pcdist::testing::kDeg;

TEST(Sensor, Hdl64HasTheTwoBlockLayout) {
  const SensorModel s = hdl64_sensor();
  ASSERT_EQ(s.beams(), 64);
  EXPECT_EQ(s.columns, 2048);
  EXPECT_DOUBLE_EQ(s.mount_height_m, 1.73);
  EXPECT_NEAR(s.elevation_rad[0], 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(s.elevation_rad[31], -8.33 * kDeg, 1e-12);
  EXPECT_NEAR(s.elevation_rad[32], -8.83 * kDeg, 1e-12);
  EXPECT_NEAR(s.elevation_rad[63], -24.33 * kDeg, 1e-12);
  EXPECT_NEAR(s.elevation_rad[1] - s.elevation_rad[0], -10.33 / 31 * kDeg, 1e-12);  // ~1/3 deg
  EXPECT_NEAR(s.elevation_rad[33] - s.elevation_rad[32], -0.5 * kDeg, 1e-12);
  EXPECT_NO_THROW(validate(s));
}

TEST(Sensor, Waymo64) {
  const SensorModel s = waymo64_sensor();
  ASSERT_EQ(s.beams(), 64);
  EXPECT_EQ(s.columns, 2650);
  EXPECT_DOUBLE_EQ(s.max_range_m, 75.0);
  EXPECT_NEAR(s.elevation_rad.front(), 2.4 * kDeg, 1e-12);
  EXPECT_NEAR(s.elevation_rad.back(), -17.6 * kDeg, 1e-12);
}

TEST(Sensor, Hdl32) {
  // the HDL-32E's published geometry: 32 beams, +10.67 to -30.67 deg, 4/3 deg apart
  const SensorModel s = hdl32_sensor();
  ASSERT_EQ(s.beams(), 32);
  EXPECT_NEAR(s.elevation_rad.front(), 10.67 * kDeg, 1e-12);
  EXPECT_NEAR(s.elevation_rad.back(), -30.67 * kDeg, 1e-12);
  for (int b = 1; b < 32; ++b) EXPECT_NEAR(s.elevation_rad[b - 1] - s.elevation_rad[b], 4.0 / 3.0 * kDeg, 1e-3 * kDeg) << b;
  EXPECT_EQ(sensor_by_name("hdl32").columns, 1080);
  EXPECT_NO_THROW(validate(s));
}

TEST(Sensor, ColumnsIncreaseInAzimuthOverOneTurn) {
  const SensorModel s = hdl64_sensor();
  EXPECT_NEAR(s.azimuth_of_column(0), std::numbers::pi / 2048, 1e-12);  // sweep starts facing forward
  EXPECT_LT(s.azimuth_of_column(2047), 2.0 * std::numbers::pi);
  EXPECT_GT(s.azimuth_of_column(1), s.azimuth_of_column(0));
}

TEST(Sensor, NamesAndErrors) {
  EXPECT_EQ(sensor_by_name("hdl64").name, "hdl64");
  EXPECT_EQ(sensor_by_name("waymo64").columns, 2650);
  try {
    sensor_by_name("vlp16");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown sensor 'vlp16'"), std::string::npos);
  }
  SensorModel s = hdl64_sensor();
  std::swap(s.elevation_rad[3], s.elevation_rad[4]);
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = hdl64_sensor();
  s.columns = 0;
  EXPECT_THROW(validate(s), std::invalid_argument);
}

}  // namespace
}  // namespace pcdist::lidar
