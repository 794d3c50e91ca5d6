#pragma once
/// @file decimation.hpp
/// Ring decimation for the 2x upsampling task: keep every second ring.

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/lidar/point_file.hpp"

namespace pcdist::lidar {

enum class KeepRings { even, odd };

/// "even" or "odd"; throws std::invalid_argument otherwise.
KeepRings parse_keep_rings(std::string_view name);

/// True if ring id `ring` is kept.
inline bool is_kept(int ring, KeepRings keep) { return (ring % 2 == 0) == (keep == KeepRings::even); }

/// Indices (ascending, i.e. original order) of the points whose ring is kept.
/// @param ring per point ring ids (>= 0), e.g. RingAssignment::ring
std::vector<Eigen::Index> decimate_indices(const std::vector<int>& ring, KeepRings keep);

/// The kept points of `file`: a strict subset in the original order, coordinates and extras copied
/// bit for bit, and a "ring" extra column holding each point's ring id (replacing one already there).
/// @throws std::invalid_argument if ring.size() != number of points or a ring id is negative;
///   std::runtime_error if no point is kept.
PointFile decimate(const PointFile& file, const std::vector<int>& ring, KeepRings keep);

}  // namespace pcdist::lidar
