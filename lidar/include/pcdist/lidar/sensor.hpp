#pragma once
/// @file sensor.hpp
/// A spinning multi-beam lidar: beam elevations, azimuth columns, mount height, range noise, dropout.
/// (Distinct from beam_table.hpp's BeamTable, which only describes the rasterisation grid.)

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pcdist::lidar {

/// The simulator's sensor. Beam 0 is the top beam; elevations descend. Column c fires at azimuth
/// azimuth_of_column(c) = (c + 0.5) * 2 pi / columns, measured from +x (forward) towards +y: like
/// KITTI, every sweep starts facing forward and azimuth increases along a ring, so
/// rings_from_firing_order (lidar/rings.hpp) finds the rings of a simulated scan from point order.
struct SensorModel {
  std::string name;
  std::vector<double> elevation_rad;  ///< per beam, beam 0 = top, strictly descending
  int columns = 2048;                 ///< azimuth steps per revolution
  double mount_height_m = 1.73;       ///< sensor origin above the road crown
  double range_noise_m = 0.02;        ///< standard deviation of the Gaussian range noise
  double min_range_m = 0.9;           ///< returns closer than this are dropped (sensor housing)
  double max_range_m = 120.0;         ///< no return beyond this range
  double beam_dropout = 0.004;        ///< mean per-beam probability that a return is lost at random
  double min_return_strength = 0.002; ///< returns weaker than this (reflectance * cos(incidence) * (r0/r)^2) are lost
  double strength_reference_m = 30.0; ///< r0 in the return-strength model

  [[nodiscard]] int beams() const { return static_cast<int>(elevation_rad.size()); }
  /// Azimuth (rad, sensor frame, x forward, y left) of column c.
  [[nodiscard]] double azimuth_of_column(int c) const;
};

/// Velodyne HDL-64E-like (KITTI): upper block 32 beams +2.0 to -8.33 deg (~1/3 deg), lower block
/// 32 beams -8.83 to -24.33 deg (1/2 deg); 2048 columns; 1.73 m mount; 2 cm noise; 120 m.
SensorModel hdl64_sensor();

/// Waymo-like 64-beam top lidar: +2.4 to -17.6 deg (uniform), 2650 columns, 75 m, 2.2 m mount.
SensorModel waymo64_sensor();

/// Velodyne HDL-32E-like (nuScenes): 32 beams +10.67 to -30.67 deg, 1.333 deg apart; 1080 columns (1/3 deg,
/// a 20 Hz sweep); 1.84 m mount; 2 cm noise; 100 m. A sensor the upsamplers never train on.
SensorModel hdl32_sensor();

/// "hdl64", "waymo64" or "hdl32". @throws std::invalid_argument "unknown sensor '<name>' (hdl64, waymo64, hdl32)".
SensorModel sensor_by_name(std::string_view name);

/// The names sensor_by_name accepts.
std::vector<std::string> sensor_names();

/// Checks a sensor: >= 1 beam, descending finite elevations in (-90, 90) deg, columns >= 1,
/// 0 <= min_range < max_range, noise >= 0, 0 <= dropout < 1. @throws std::invalid_argument naming the field.
void validate(const SensorModel& sensor);

}  // namespace pcdist::lidar
