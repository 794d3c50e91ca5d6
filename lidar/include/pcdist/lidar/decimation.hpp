#pragma once
/// @file decimation.hpp
/// Ring decimation for the k x upsampling task (k = 2, 4, 8): keep every k-th ring.

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/lidar/point_file.hpp"

namespace pcdist::lidar {

enum class KeepRings { even, odd };

/// "even" or "odd"; throws std::invalid_argument otherwise.
KeepRings parse_keep_rings(std::string_view name);

/// True if ring id `ring` (>= 0) is kept by a factor-`factor` decimation: ring mod factor = 0 (even) or 1 (odd).
/// factor 2: the even or the odd rings; factor 4, even: 0, 4, 8, ...; factor 4, odd: 1, 5, 9, ...
inline bool is_kept(int ring, KeepRings keep, int factor = 2) { return ring % factor == (keep == KeepRings::even ? 0 : 1); }

/// @throws std::invalid_argument "<function>: factor must be 2, 4 or 8, got F".
void check_decimation_factor(int factor, const char* function);

/// Indices (ascending, i.e. original order) of the points whose ring is kept.
/// @param ring per point ring ids (>= 0), e.g. RingAssignment::ring
/// @param factor keep one ring in `factor` (2, 4 or 8)
std::vector<Eigen::Index> decimate_indices(const std::vector<int>& ring, KeepRings keep, int factor = 2);

/// The kept points of `file`: a strict subset in the original order, coordinates and extras copied
/// bit for bit, and a "ring" extra column holding each point's ring id (replacing one already there).
/// @throws std::invalid_argument if ring.size() != number of points, a ring id is negative or the factor is not
///   2, 4 or 8; std::runtime_error if no point is kept.
PointFile decimate(const PointFile& file, const std::vector<int>& ring, KeepRings keep, int factor = 2);

}  // namespace pcdist::lidar
