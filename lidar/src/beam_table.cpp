#include "pcdist/lidar/beam_table.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::lidar {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// `count` elevations from `top_deg` down to `bottom_deg`, evenly spaced, appended in radians.
void append_block(std::vector<double>& out, double top_deg, double bottom_deg, int count) {
  for (int i = 0; i < count; ++i) {
    const double t = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
    out.push_back((top_deg + t * (bottom_deg - top_deg)) * kDeg);
  }
}

}  // namespace

BeamTable hdl64() {
  BeamTable t{.name = "hdl64", .elevation_rad = {}, .columns = 2048, .mount_height_m = 1.73, .max_range_m = 120.0};
  append_block(t.elevation_rad, 2.0, -8.33, 32);
  append_block(t.elevation_rad, -8.83, -24.33, 32);
  return t;
}

BeamTable waymo64() {
  BeamTable t{.name = "waymo64", .elevation_rad = {}, .columns = 2650, .mount_height_m = 2.0, .max_range_m = 75.0};
  append_block(t.elevation_rad, 2.4, -17.6, 64);
  return t;
}

BeamTable beam_table_of(const SensorModel& sensor) {
  return {.name = sensor.name, .elevation_rad = sensor.elevation_rad, .columns = sensor.columns,
          .mount_height_m = sensor.mount_height_m, .max_range_m = sensor.max_range_m};
}

BeamTable hdl32() { return beam_table_of(hdl32_sensor()); }

BeamTable beam_table_by_name(std::string_view name) {
  if (name == "hdl64") return hdl64();
  if (name == "waymo64") return waymo64();
  if (name == "hdl32") return hdl32();
  throw std::invalid_argument(fmt::format("beam table: unknown name '{}' (known: hdl64, waymo64, hdl32)", name));
}

void validate_beam_table(const BeamTable& table) {
  const std::string name = table.name.empty() ? std::string("beam table") : table.name;
  if (table.elevation_rad.empty()) throw std::invalid_argument(name + ": no beams");
  for (std::size_t b = 0; b < table.elevation_rad.size(); ++b) {
    const double e = table.elevation_rad[b];
    if (!std::isfinite(e) || std::abs(e) >= std::numbers::pi / 2) {
      throw std::invalid_argument(fmt::format("{}: beam {} elevation {} is not in (-pi/2, pi/2)", name, b, e));
    }
    if (b > 0 && !(e < table.elevation_rad[b - 1])) {
      throw std::invalid_argument(fmt::format("{}: elevations must be strictly descending (beam {})", name, b));
    }
  }
  if (table.columns <= 0) throw std::invalid_argument(fmt::format("{}: columns must be > 0, got {}", name, table.columns));
  if (!(table.max_range_m > 0.0)) throw std::invalid_argument(name + ": max range must be > 0");
}

int nearest_beam(const BeamTable& table, double elevation_rad) {
  const auto& e = table.elevation_rad;
  // first beam at or below the elevation (descending order)
  int lo = 0, hi = static_cast<int>(e.size());
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (e[mid] > elevation_rad) lo = mid + 1; else hi = mid;
  }
  if (lo == 0) return 0;
  if (lo == static_cast<int>(e.size())) return lo - 1;
  return (e[lo - 1] - elevation_rad) <= (elevation_rad - e[lo]) ? lo - 1 : lo;
}

}  // namespace pcdist::lidar
