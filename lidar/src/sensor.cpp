#include "pcdist/lidar/sensor.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::lidar {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

/// n values from a to b inclusive, in degrees -> radians.
void append_linspace_deg(std::vector<double>& out, double a, double b, int n) {
  for (int i = 0; i < n; ++i) out.push_back((a + (b - a) * i / (n - 1)) * kDeg);
}
}  // namespace

double SensorModel::azimuth_of_column(int c) const {
  return (c + 0.5) * 2.0 * std::numbers::pi / columns;
}

SensorModel hdl64_sensor() {
  SensorModel s;
  s.name = "hdl64";
  append_linspace_deg(s.elevation_rad, 2.0, -8.33, 32);    // upper block, ~0.333 deg
  append_linspace_deg(s.elevation_rad, -8.83, -24.33, 32); // lower block, 0.5 deg
  s.columns = 2048;
  s.mount_height_m = 1.73;
  s.range_noise_m = 0.02;
  s.max_range_m = 120.0;
  return s;
}

SensorModel waymo64_sensor() {
  SensorModel s;
  s.name = "waymo64";
  append_linspace_deg(s.elevation_rad, 2.4, -17.6, 64);
  s.columns = 2650;
  s.mount_height_m = 2.2;
  s.range_noise_m = 0.015;
  s.max_range_m = 75.0;
  s.strength_reference_m = 25.0;
  return s;
}

SensorModel hdl32_sensor() {
  SensorModel s;
  s.name = "hdl32";
  append_linspace_deg(s.elevation_rad, 10.67, -30.67, 32);  // 1.333 deg apart
  s.columns = 1080;  // 1/3 deg: 20 Hz, as nuScenes records it
  s.mount_height_m = 1.84;
  s.range_noise_m = 0.02;
  s.max_range_m = 100.0;
  return s;
}

std::vector<std::string> sensor_names() { return {"hdl64", "waymo64", "hdl32"}; }

SensorModel sensor_by_name(std::string_view name) {
  if (name == "hdl64") return hdl64_sensor();
  if (name == "waymo64") return waymo64_sensor();
  if (name == "hdl32") return hdl32_sensor();
  throw std::invalid_argument(fmt::format("unknown sensor '{}' (hdl64, waymo64, hdl32)", name));
}

void validate(const SensorModel& s) {
  const auto bad = [&](std::string_view what) {
    throw std::invalid_argument(fmt::format("sensor '{}': {}", s.name, what));
  };
  if (s.elevation_rad.empty()) bad("no beams");
  for (std::size_t i = 0; i < s.elevation_rad.size(); ++i) {
    const double e = s.elevation_rad[i];
    if (!std::isfinite(e) || std::abs(e) >= std::numbers::pi / 2) bad(fmt::format("beam {}: elevation out of range", i));
    if (i > 0 && !(e < s.elevation_rad[i - 1])) bad(fmt::format("beam {}: elevations must descend", i));
  }
  if (s.columns < 1) bad("columns must be >= 1");
  if (!(s.min_range_m >= 0 && s.min_range_m < s.max_range_m)) bad("need 0 <= min_range < max_range");
  if (!(s.range_noise_m >= 0)) bad("range noise must be >= 0");
  if (!(s.beam_dropout >= 0 && s.beam_dropout < 1)) bad("beam dropout must be in [0, 1)");
  if (!(s.mount_height_m > 0)) bad("mount height must be > 0");
}

}  // namespace pcdist::lidar
