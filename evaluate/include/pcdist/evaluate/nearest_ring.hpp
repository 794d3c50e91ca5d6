#pragma once
/// @file nearest_ring.hpp
/// Assigning points that carry no ring id (an upsampler's output) to the scan lines of the ground truth.

#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/rings.hpp"

namespace pcdist::evaluate {

/// For every point, the ring b (among the fits with at least one point) with the smallest angular
/// residual |atan2(z - h_b, r) - e_b|, r = hypot(x, y), where e_b and h_b are the ring's fitted elevation and
/// beam-origin height (lidar::fit_ring_ids; ring_fit.hpp explains the fit).
/// @param points N by 3, sensor frame
/// @param fits   per ring id, as lidar::fit_ring_ids(..., RingNumbering::by_id) returns them
/// @return N ring ids
/// @throws std::invalid_argument when no fit has points.
/// @note O(N x rings). A point half-way between two lines goes to either; ties to the lower id.
std::vector<int> nearest_rings(const Cloud& points, const std::vector<lidar::RingFit>& fits);

}  // namespace pcdist::evaluate
