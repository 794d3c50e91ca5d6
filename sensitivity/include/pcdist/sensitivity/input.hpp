#pragma once
/// @file input.hpp
/// Where a sweep's points come from: a point file or the built-in synthetic scan, and the patch of N
/// points cut from it. Each source is one function, so the lidar patches / ring assignment / simulator
/// code can replace the placeholders here without touching the runner or the CLI.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::sensitivity {

/// A cloud with per-point ring ids.
struct SweepInput {
  std::string name;          ///< path, or "simulate:<what>"
  Cloud points;              ///< N by 3, sensor frame (sensor at the origin)
  std::vector<int> rings;    ///< N ring ids (beam index) or empty when unknown
  std::string rings_source;  ///< "file column 'ring'", "elevation gaps (estimated)", "simulated", ...
};

/// The built-in input of --simulate, the one place that says what it is: the lidar simulator's
/// procedural street seen by the HDL-64E-like sensor (lidar::simulate_street(hdl64_sensor(), seed)),
/// rings = beam index (0 = top).
SweepInput simulated_input(std::uint64_t seed);

/// Reads a point file. Rings: lidar::assign_rings(file, RingSource::automatic) — the "ring" column
/// if the file has one, else firing order.
/// @throws std::runtime_error / std::invalid_argument from the reader
SweepInput file_input(const std::filesystem::path& path, const lidar::ReadOptions& options = {});

/// A patch: the rows of the source it holds, and its points and rings.
struct Patch {
  Cloud points;
  std::vector<int> rings;                 ///< empty when the source has none
  std::vector<Eigen::Index> source_rows;  ///< ascending
  Eigen::Index centre_row = -1;
  double radius = 0.0;                    ///< distance from the centre to the farthest patch point
};

/// N points cut from the input deterministically: the N nearest points (ties by row) to a centre row
/// drawn uniformly from the seed; the patch keeps the source's row order. The lidar patches API will
/// replace this function's body.
/// @throws std::invalid_argument "pcdist::sensitivity::cut_patch: points ..." if points < 1 or > #points
Patch cut_patch(const SweepInput& input, Eigen::Index points, std::uint64_t seed);

}  // namespace pcdist::sensitivity
