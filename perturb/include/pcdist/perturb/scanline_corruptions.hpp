#pragma once
/// @file scanline_corruptions.hpp
/// Known corruptions of a ground-truth lidar scan, for calibrating metrics: which ones reward
/// scan-line structure and which tolerate scatter between the lines.
///
/// Geometry (lidar/rings.hpp): ring b has a fitted elevation e_b and beam-origin height h_b
/// (lidar::fit_rings), its points lie on z = h_b + r tan(e_b), r = hypot(x, y). About its beam
/// origin a point of ring b has elevation e = atan2(z - h_b, r) and range rho = hypot(r, z - h_b).
/// Moving a point "in elevation by delta" keeps its azimuth and rho and sets e' = e + delta:
///   r' = rho cos e',  z' = h_b + rho sin e',  (x', y') = (x, y) r' / r,
/// a rotation by delta about the horizontal axis through the beam origin normal to the point's
/// azimuth; the point moves by the chord 2 rho sin(|delta| / 2) ~ rho |delta|. Positive delta is
/// upwards. A point with r = 0 (no azimuth) is moved in the x-z half-plane x >= 0; one with
/// |e'| > pi/2 passes over the vertical and comes out at the opposite azimuth (r' < 0), as the
/// rotation does — irrelevant for moves of a beam spacing (~0.4 deg on an HDL-64E).
/// The local beam spacing s_b is the mean |e_b - e_n| over ring b's neighbours n in elevation
/// order (two, or one at the top and bottom ring); see local_beam_spacing.
///
/// Rings are the distinct ids present in `ring` (any ids >= 0; gaps allowed). They are fitted with
/// lidar::fit_rings on the input scan, ids in ascending order: a ring with fewer than 3 points, or
/// without spread in range (e.g. ground only), or whose fitted offset is an outlier, borrows the
/// offset h of the nearest fitted ring (by id among the rings present; 0 if no ring has a fit) and
/// gets the elevation of its mean point about that origin; it then counts in the spacing like any
/// ring. A 1-point ring is therefore a ring at exactly that point's elevation.
///
/// Every function returns the corrupted cloud with each output point's ring id (that of the input
/// point it came from, which is also the ring whose beam origin it was moved about). Points that
/// are not moved (delta = 0, unselected rings, remove_ring's survivors) are copied bit for bit and
/// stay in input order. Randomness is drawn serially in row order from the seed (random.hpp), one
/// draw per point, so the output does not depend on the thread count or platform.

#include <cstdint>
#include <functional>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/decimation.hpp"

namespace pcdist::perturb {

/// A corrupted scan and its ring ids.
struct CorruptedScan {
  Cloud points;           ///< M by 3
  std::vector<int> ring;  ///< M ring ids, per output row
};

/// Local beam spacing: with the rings sorted by elevation (stable, ties keep input order),
/// s_b = (|e_b - e_above| + |e_b - e_below|) / 2, or the one difference at either end.
/// @param elevation_rad one elevation per ring, any order (R >= 2), finite
/// @return R spacings in rad, in the order of `elevation_rad`
/// @throws std::invalid_argument for fewer than 2 rings or a non-finite elevation
/// @note Two rings at the same elevation give each other a zero difference (a split ring halves
///   its neighbours' spacing). O(R log R).
std::vector<double> local_beam_spacing(const std::vector<double>& elevation_rad);

/// Gaussian scatter across the scan lines: every point of ring b moved in elevation by
/// delta ~ N(0, (fraction s_b)^2) (one standard normal per point, row order).
/// @param points   N by 3, finite, N >= 1
/// @param ring     N ring ids >= 0, at least 2 distinct
/// @param fraction noise standard deviation in beam spacings, finite, >= 0 (the calibration uses
///   1/4, 1/2 and 1); 0 returns the input unchanged
/// @param seed     the draws
/// @return N points (row i is input row i moved) and the input ring ids
/// @throws std::invalid_argument naming the function for ring.size() != N, a negative id, a
///   non-finite coordinate, an empty cloud, fewer than 2 rings, or a negative / non-finite fraction
/// @note O(N + R log R); the elevation change of a point is delta exactly (up to float rounding).
CorruptedScan elevation_jitter(const Cloud& points, const std::vector<int>& ring, double fraction,
                               std::uint64_t seed);

/// No scan-line structure left: every point of ring b moved in elevation by
/// delta = s_b (u - 1/2), u ~ U[0, 1) (one draw per point), so the points of a ring spread
/// uniformly over the band [e - s_b / 2, e + s_b / 2) around their elevation e: the same count,
/// the gaps between lines filled. Elevation offsets have mean 0 and variance s_b^2 / 12.
/// @param points N by 3, finite, N >= 1
/// @param ring   N ring ids >= 0, at least 2 distinct
/// @param seed   the draws
/// @return N points (row i is input row i moved) and the input ring ids
/// @throws std::invalid_argument naming the function for ring.size() != N, a negative id, a
///   non-finite coordinate, an empty cloud or fewer than 2 rings
/// @note O(N + R log R).
CorruptedScan spread_between_lines(const Cloud& points, const std::vector<int>& ring, std::uint64_t seed);

/// The ring with the median fitted elevation among the rings that have points: rings sorted by
/// e_b ascending (ties by id), the one at position floor((R - 1) / 2), i.e. the lower middle ring
/// for an even R. remove_ring's default choice: a ring in the middle of the scan with neighbours
/// on both sides (for R >= 3).
/// @param points N by 3, finite, N >= 1
/// @param ring   N ring ids >= 0
/// @return a ring id present in `ring`
/// @throws std::invalid_argument naming the function for ring.size() != N, a negative id, a
///   non-finite coordinate or an empty cloud
int median_elevation_ring(const Cloud& points, const std::vector<int>& ring);

/// A missing scan line: every point whose ring id is `which` removed, the others kept bit for bit
/// in input order. Choose `which` explicitly or with median_elevation_ring(points, ring).
/// @param points N by 3, finite, N >= 1
/// @param ring   N ring ids >= 0
/// @param which  a ring id with at least one point
/// @return N - (points of ring `which`) points and their ring ids
/// @throws std::invalid_argument naming the function for ring.size() != N, a negative id, a
///   non-finite coordinate, an empty cloud, a `which` that no point has, or when `which` is the
///   only ring (nothing would be left)
/// @note O(N); no fit, no randomness (the number of points changes: unlike perturb::ring_dropout
///   nothing is refilled).
CorruptedScan remove_ring(const Cloud& points, const std::vector<int>& ring, int which);

/// Scan lines in the wrong place: every point of a ring b with shifted(b) moved in elevation by
/// delta = -fraction s_b, i.e. downwards (towards the next lower ring); other points unchanged.
/// With fraction = 1/2 the points of a ring land half-way to the next lower beam where the two
/// neighbouring gaps are equal (in general at e - (gap above + gap below) / 4), still about their
/// own beam origin h_b.
/// @param points   N by 3, finite, N >= 1
/// @param ring     N ring ids >= 0, at least 2 distinct
/// @param shifted  true for the ring ids to move (called once per distinct id present)
/// @param fraction shift in beam spacings, finite, >= 0
/// @return N points (row i is input row i, moved if its ring is selected) and the input ring ids
/// @throws std::invalid_argument naming the function for ring.size() != N, a negative id, a
///   non-finite coordinate, an empty cloud, fewer than 2 rings, a negative / non-finite fraction
///   or an empty `shifted`
/// @note Spacings are those of the full input scan, shifted rings included. Selecting no ring
///   returns the input unchanged. O(N + R log R).
CorruptedScan shift_rings(const Cloud& points, const std::vector<int>& ring, const std::function<bool(int)>& shifted,
                          double fraction);

/// shift_rings for the rings a 2x decimation drops: ids with !lidar::is_kept(id, kept), e.g. the
/// odd ids for KeepRings::even (the calibration's case).
/// @throws as the predicate overload, naming shift_rings
CorruptedScan shift_rings(const Cloud& points, const std::vector<int>& ring, lidar::KeepRings kept, double fraction);

}  // namespace pcdist::perturb
