#pragma once
/// @file simulator.hpp
/// The built-in lidar simulator: casts every beam x column ray of a SensorModel into a Scene.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/scene.hpp"
#include "pcdist/lidar/sensor.hpp"

namespace pcdist::lidar {

struct SimulationOptions {
  std::uint64_t seed = 0;  ///< noise and dropout stream (the scene has its own seed)
  bool noise = true;       ///< Gaussian range noise of SensorModel::range_noise_m
  bool dropout = true;     ///< random per-beam dropout and the weak-return threshold
};

/// One simulated revolution, in firing order (ring 0 = top beam, all its columns, then ring 1, ...).
struct Scan {
  Cloud points;                    ///< N by 3, sensor frame (x forward, y left, z up), metres
  std::vector<int> ring;           ///< N: beam index, 0 = top
  std::vector<int> column;         ///< N: azimuth column, see SensorModel::azimuth_of_column
  std::vector<float> intensity;    ///< N: reflectance * |cos(incidence)|, in [0, 1]
  std::vector<int> no_returns_per_ring;  ///< rays of each beam that gave no point (sky, range, dropout)
  std::size_t rays = 0;            ///< beams * columns
  std::size_t no_returns = 0;      ///< rays - N

  /// PointFile with extras "intensity", "ring", "column" (only_intensity: just "intensity", which makes a
  /// 4-float KITTI-like .bin).
  [[nodiscard]] PointFile to_point_file(bool only_intensity = false) const;
};

/// Casts all rays. Per column, only shapes whose xy bounding circle overlaps the column's azimuth are tested.
/// @param sensor validated with validate(sensor)
/// @return returns with min_range < r <= max_range, firing order; no-returns omitted and counted
/// @note deterministic in (sensor, scene, options.seed): each ray has its own random stream. O(rays * candidates).
Scan simulate(const SensorModel& sensor, const Scene& scene, const SimulationOptions& options = {});

/// simulate(sensor, make_street(seed), {.seed = seed}): what `pcdist simulate --seed` writes.
Scan simulate_street(const SensorModel& sensor, std::uint64_t seed);

}  // namespace pcdist::lidar
