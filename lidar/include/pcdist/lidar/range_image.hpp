#pragma once
/// @file range_image.hpp
/// Rasterising a scan into an H x W range image (row = ring, column = azimuth bin) that keeps,
/// per cell, the index of the original point: converting back returns the original points exactly.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"

namespace pcdist::lidar {

struct RangeImageOptions {
  int height = 64;    ///< rows (KITTI: 64 beams)
  int width = 2048;   ///< columns over [azimuth_min, azimuth_max)
  /// Azimuth sector atan2(y, x) covered by the columns; the default is the full circle.
  /// Column c covers [azimuth_max - (c+1) w, azimuth_max - c w), w = (max - min) / width:
  /// column 0 is the leftmost (largest azimuth), as the image a forward-facing viewer sees.
  double azimuth_min_rad = -3.14159265358979323846;
  double azimuth_max_rad = 3.14159265358979323846;
};

struct RangeImage {
  int height = 0, width = 0;
  double azimuth_min_rad = 0.0, azimuth_max_rad = 0.0;
  std::vector<float> range;              ///< height * width, row-major; 3D range of the kept point, 0 where empty
  std::vector<std::int32_t> index;       ///< height * width; original point index, -1 where empty
  Eigen::Index collisions = 0;           ///< points that fell in an occupied cell (the nearer point is kept)
  Eigen::Index outside = 0;              ///< points outside the azimuth sector (not rasterised)

  [[nodiscard]] bool hit(int row, int col) const { return index[static_cast<std::size_t>(row) * width + col] >= 0; }
  [[nodiscard]] std::int32_t at(int row, int col) const { return index[static_cast<std::size_t>(row) * width + col]; }
  [[nodiscard]] Eigen::Index hits() const;
};

/// Rasterises `points`: point i goes to row rows[i] and the column of its azimuth.
/// Collisions: when two points fall in one cell the one with the smaller range is kept (the
/// farther one is occluded from the sensor's view of that cell); `collisions` counts the points dropped.
/// Ties in range keep the lower index. Points outside the sector are counted in `outside`.
/// @param points N by 3
/// @param rows   N row ids in [0, height) (e.g. RingAssignment::ring or its beams)
/// @throws std::invalid_argument for an empty or non-finite cloud, rows.size() != N, a row outside
///   [0, height), height/width <= 0 or an empty/non-finite sector.
/// @note O(N + H W).
RangeImage rasterize(const Cloud& points, const std::vector<int>& rows, const RangeImageOptions& options = {});

/// The original indices of the occupied cells, row-major (row 0 first, then by column).
std::vector<Eigen::Index> kept_indices(const RangeImage& image);

/// The original points of the occupied cells (bit-identical rows of `points`), row-major order.
/// @throws std::invalid_argument if an index is outside `points`.
Cloud to_cloud(const RangeImage& image, const Cloud& points);

}  // namespace pcdist::lidar
