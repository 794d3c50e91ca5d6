#pragma once
/// @file beam_table.hpp
/// Elevation tables of spinning multi-beam lidars (HDL-64E-like, Waymo-like, HDL-32E-like): the rows of a range
/// image, the beams of the simulator, the bins of elevation-based ring assignment.

#include <string>
#include <string_view>
#include <vector>

#include "pcdist/lidar/sensor.hpp"

namespace pcdist::lidar {

/// A spinning lidar's beams. Beam b has elevation elevation_rad[b]; beams are sorted by elevation,
/// descending (beam 0 is the top one), so a beam index is a range-image row.
struct BeamTable {
  std::string name;                  ///< "hdl64", "waymo64", ...
  std::vector<double> elevation_rad; ///< one per beam, strictly descending, radians
  int columns = 2048;                ///< azimuth samples per revolution (range-image width)
  double mount_height_m = 1.73;      ///< sensor height above the ground
  double max_range_m = 120.0;        ///< farthest return

  [[nodiscard]] int beams() const { return static_cast<int>(elevation_rad.size()); }
};

/// Velodyne HDL-64E (KITTI) nominal table: 64 beams, upper block of 32 from +2.0 deg to -8.33 deg
/// (about 1/3 deg apart), lower block of 32 from -8.83 deg to -24.33 deg (1/2 deg apart);
/// 2048 columns, mounted at 1.73 m, 120 m range.
/// @note nominal: a real unit's calibrated elevations differ by up to a few tenths of a degree
///   (KITTI's fitted elevations: +1.94 deg .. -8.71 deg for the upper block), which is why
///   elevation-based ring assignment calibrates against the scan (rings.hpp).
BeamTable hdl64();

/// Waymo-like top lidar: 64 beams uniformly from +2.4 deg to -17.6 deg, 2650 columns,
/// mounted at 2.0 m, 75 m range.
BeamTable waymo64();

/// The rasterisation table of a simulator sensor: its elevations, columns, mount height and range.
BeamTable beam_table_of(const SensorModel& sensor);

/// HDL-32E-like: the table of hdl32_sensor() (32 beams +10.67 to -30.67 deg, 1080 columns, 1.84 m, 100 m).
BeamTable hdl32();

/// "hdl64", "waymo64" or "hdl32".
/// @throws std::invalid_argument "beam table: unknown name '<name>' (known: hdl64, waymo64, hdl32)".
BeamTable beam_table_by_name(std::string_view name);

/// Throws std::invalid_argument "<table name>: <reason>" unless the table has at least one beam,
/// finite strictly descending elevations within (-pi/2, pi/2), columns > 0 and max range > 0.
void validate_beam_table(const BeamTable& table);

/// The beam whose elevation is nearest to `elevation_rad` (ties: the upper beam).
/// @note O(log beams).
int nearest_beam(const BeamTable& table, double elevation_rad);

}  // namespace pcdist::lidar
