#pragma once
/// @file ring_fit.hpp
/// The beams of a scan whose points carry ring ids of any values (a ring column, decimated ids such as
/// 0, 2, 4, ..., ids with gaps): each ring's line z = h + r tan(e), r = hypot(x, y), fitted by least
/// squares in z over its points (lidar::fit_rings; rings.hpp explains the geometry),
///     tan(e) = sum_i (r_i - mean r)(z_i - mean z) / sum_i (r_i - mean r)^2,   h = mean z - tan(e) mean r.
/// A ring with fewer than 3 points, less than 0.1 m std in range or an offset more than 0.1 m from the
/// median offset takes h from the nearest fitted ring in the numbering below (the lower one of two at the
/// same distance; h = 0 when no ring is fitted) and e = atan2(mean z - h, mean r).

#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/rings.hpp"

namespace pcdist::lidar {

/// How the rings are numbered for the fit, which decides the "nearest fitted ring" a ring borrows h from.
enum class RingNumbering {
  /// Every id 0 .. max id is a ring, those without points included (their fit has points = 0): the
  /// nearest ring is counted in ids (between ids 0, 5 and 6, 5 is nearer to 6).
  by_id,
  /// Only the ids present, in ascending order, renumbered 0 .. R-1: the nearest ring is counted in
  /// positions among them (between ids 0, 5 and 6, 5 is as near to 0 as to 6).
  present_ids,
};

/// The fitted rings of a scan with arbitrary ring ids.
struct FittedRingIds {
  std::vector<int> ids;       ///< ids[k]: the ring id of fits[k] (by_id: k itself; present_ids: ascending)
  std::vector<int> index;     ///< per point: the k of its ring
  std::vector<RingFit> fits;  ///< per ring k: its line and point count
};

/// Fits the rings given by `ring` (one id >= 0 per row of `points`) as the file comment says.
/// @param points N by 3, sensor frame, metres
/// @throws std::invalid_argument "pcdist::lidar::fit_ring_ids: ..." when ring.size() != N or an id is negative
/// @note O(N log R).
FittedRingIds fit_ring_ids(const Cloud& points, const std::vector<int>& ring, RingNumbering numbering);

}  // namespace pcdist::lidar
