#pragma once
/// @file ring_column.hpp
/// The point files `pcdist patches` and `pcdist partition` write: rows taken from a scan, with the scan's ring ids.

#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::cli {

/// `points` (row r taken from row source_rows[r] of a scan) as a point file with a "ring" column holding
/// ring[source_rows[r]]: the ring ids of that scan (e.g. lidar::assign_rings(scan).ring).
inline lidar::PointFile with_ring_column(Cloud points, const std::vector<int>& ring, const std::vector<Eigen::Index>& source_rows) {
  lidar::PointFile f;
  f.points = std::move(points);
  f.extra_names = {"ring"};
  f.extras.resize(f.points.rows(), 1);
  for (Eigen::Index r = 0; r < f.points.rows(); ++r)
    f.extras(r, 0) = static_cast<float>(ring[static_cast<std::size_t>(source_rows[static_cast<std::size_t>(r)])]);
  return f;
}

}  // namespace pcdist::cli
