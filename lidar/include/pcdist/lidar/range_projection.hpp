#pragma once
/// @file range_projection.hpp
/// The spherical projection between points and an H x W range image, the layout learned upsamplers
/// (TULIP, ILN, LiDAR-SR) read and write: row = beam (row 0 = the highest beam), column = azimuth bin,
/// pixel = 3D range in metres, 0 (or negative) = no return.
///
/// For a point p = (x, y, z) (sensor frame, +x forward, +y left, +z up):
///   range   R = ||p||,  elevation e = atan2(z, hypot(x, y)),  azimuth a = atan2(y, x) in (-pi, pi]
///   row     = the beam of the table whose elevation is nearest to e (lidar::nearest_beam)
///   column  c = floor(W/2 + s a / dA) mod W,  dA = 2 pi / W,
///           s = +1 (counterclockwise: azimuth grows with the column, TULIP's KITTI images) or -1 (clockwise)
/// so the forward axis (a = 0) is the left edge of column W/2 and the rear (a = pi) the seam at column 0.
/// Back from pixel (row, c) with range R > 0:
///   a = s (c + 1/2 - W/2) dA,  e = elevation[row],  p = R (cos e cos a, cos e sin a, sin e)
/// i.e. the centre of the cell's azimuth bin on the beam's cone, from the sensor origin (no mount offsets).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/beam_table.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::lidar {

enum class AzimuthDirection {
  counterclockwise,  ///< column grows with atan2(y, x) (seen from above, +x forward, +y left)
  clockwise,         ///< column grows with -atan2(y, x) (the 64 x 2048 image of lidar::rasterize)
};

/// A range image's geometry: the rows' elevations (BeamTable, beam 0 = row 0 = the top beam), the
/// width W (beams.columns) and the azimuth direction. beams.max_range_m: farther returns are no return.
struct RangeProjection {
  BeamTable beams;
  AzimuthDirection azimuth = AzimuthDirection::counterclockwise;

  [[nodiscard]] int height() const { return beams.beams(); }
  [[nodiscard]] int width() const { return beams.columns; }
};

/// Named projections:
///  - "kitti": TULIP/ILN's KITTI HDL-64E images, 64 x 1024, 64 rows evenly from +2.0 deg to -24.8 deg
///    (26.8 / 63 deg apart), counterclockwise, 120 m;
///  - "hdl64", "waymo64", "hdl32": the beam tables of beam_table.hpp (the simulator's sensors) with
///    their own column counts (2048, 2650, 1080), counterclockwise.
/// @throws std::invalid_argument "range projection: unknown name '<name>' (known: kitti, hdl64, waymo64, hdl32,
///   or a .json file)".
RangeProjection range_projection_by_name(std::string_view name);

/// Parses a JSON beam table: {"elevations_deg": [top .. bottom], "width": W (default 1024),
/// "azimuth": "counterclockwise" | "clockwise" (default counterclockwise), "max_range_m": M (default 120),
/// "name": "..." (default: `name`)}. Elevations in degrees, strictly descending (row 0 = the top beam).
/// @throws std::invalid_argument "<name>: <reason>" for malformed JSON, a missing or non-numeric field,
///   elevations not strictly descending or outside (-90, 90), width <= 0, an unknown azimuth or key.
RangeProjection range_projection_from_json(std::string_view text, std::string_view name);

/// A name of range_projection_by_name, or the path of a JSON file (ends in .json) read by
/// range_projection_from_json. @throws std::invalid_argument / std::runtime_error naming the spec or file.
RangeProjection range_projection(std::string_view spec);

/// The column of azimuth `azimuth_rad` (see the file comment), in [0, W).
int projection_column(const RangeProjection& projection, double azimuth_rad);

/// The azimuth of the centre of column `column`, in (-pi, pi].
double column_azimuth(const RangeProjection& projection, int column);

/// A range image: H x W ranges, row-major, metres, 0 = no return.
struct ProjectedImage {
  int height = 0, width = 0;
  std::vector<float> range;      ///< height * width
  Eigen::Index points = 0;       ///< points given
  Eigen::Index collisions = 0;   ///< points that fell in an occupied cell (the nearer point is kept)
  Eigen::Index outside = 0;      ///< points more than half a beam spacing above the top / below the bottom beam
  Eigen::Index beyond_range = 0; ///< points with R > max_range_m, or R = 0 (not written: no return)
  [[nodiscard]] Eigen::Index hits() const;  ///< pixels with a return: points - collisions - outside - beyond_range
};

/// Projects points into a range image (see the file comment). A cell hit twice keeps the smaller range
/// (ties: the earlier point); collisions counts the others.
/// @throws std::invalid_argument naming pcdist::lidar::project_to_range_image for non-finite points or an
///   invalid table (validate_beam_table).
/// @note O(N log H + H W).
ProjectedImage project_to_range_image(const Cloud& points, const RangeProjection& projection);

/// The points of the pixels with a return (range > 0 and finite), row by row, columns left to right, with an
/// extra "ring" = the pixel's row (beam id, 0 = top).
/// @param range height * width values, row-major, metres
/// @throws std::invalid_argument "<name>: range image is H x W but the projection is H' x W'" when the
///   sizes differ; std::runtime_error "<name>: range image has no return" when no pixel is > 0.
PointFile points_from_range_image(const std::vector<float>& range, int height, int width,
                                  const RangeProjection& projection, std::string_view name = "range image");

/// Writes a range image as a NumPy .npy file, dtype '<f4', shape (H, W), C order.
/// @throws std::runtime_error "<path>: cannot open for writing / cannot write: ..." on I/O failure.
void write_range_image(const std::filesystem::path& path, const ProjectedImage& image);

}  // namespace pcdist::lidar
