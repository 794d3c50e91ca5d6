#pragma once
/// @file scanline_fidelity.hpp
/// Two measures of upsampled lidar output that the distances do not capture. Torch-free.
///
/// Scan-line fidelity. A real scan's points lie on its beams' cones: beam b (elevation e_b, origin h_b
/// above the sensor origin) hits z = h_b + r tan(e_b) at horizontal range r (lidar/rings.hpp). For an
/// output point p (metres, sensor frame) with r = hypot(p_x, p_y), its angular residual to beam b is
/// a_b = atan2(p_z - h_b, r) - e_b; the nearest beam b* minimises |a_b|, and the point's score is
///     s(p) = min(1, |a_b*| / spacing(b*)),   spacing(b) = (e_{b-1} - e_{b+1}) / 2 (one-sided at the ends),
/// i.e. the distance to the nearest real scan line in units of the local beam spacing. The fidelity of a
/// cloud is the mean score: 0 = every point on a scan line, 0.25 = elevations uniformly spread between
/// lines, 0.5 = every point half-way between two lines. `off_line` is the fraction with s > 0.25. The beams
/// (e_b, h_b) are fitted to the full-resolution ground-truth scan (lidar::fit_rings), all rings, kept and dropped.
///
/// Coverage ("CD leaves sparse areas"): the fraction of target points that have an output point within
/// tau, tau = the median over the target of the distance from a target point to its nearest other target
/// point (the target's own point spacing). 1 = no part of the target is left empty.

#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::evaluate {

/// Beam cones sorted by elevation, descending.
struct BeamLines {
  std::vector<double> elevation_rad;
  std::vector<double> offset_m;
};

/// Fits every ring of a full-resolution scan (rings with at least `min_points` points).
/// @throws std::runtime_error when fewer than 2 rings can be fitted.
BeamLines beam_lines_from_scan(const Cloud& scan, const std::vector<int>& ring, int min_points = 20);

struct FidelityResult {
  double mean = 0.0;      ///< mean s(p), beam spacings (lower is better)
  double off_line = 0.0;  ///< fraction of points with s(p) > 0.25
};

/// Scan-line fidelity of `points` (metres, sensor frame). O(#points x beams).
FidelityResult scanline_fidelity(const Cloud& points, const BeamLines& beams);

/// Coverage of `target` by `output` (any common frame). O((#output + #target) log) via kd-trees / brute force.
double coverage(const Cloud& output, const Cloud& target);

}  // namespace pcdist::evaluate
