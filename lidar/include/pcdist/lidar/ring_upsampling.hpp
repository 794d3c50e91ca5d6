#pragma once
/// @file ring_upsampling.hpp
/// Non-learned baselines for the 2x ring-upsampling task: a low-resolution scan holds every second
/// ring of a real scan (lidar::decimate); an upsampler must recover the dropped rings, one between
/// each pair of neighbouring kept rings. Every upsampling table carries these rows.
///
/// Geometry (as in rings.hpp): a point p = (x, y, z) has azimuth a = atan2(y, x) and horizontal
/// range r = hypot(x, y); ring k is the beam z = h_k + r tan(e_k) (lidar::fit_rings). Rings are put
/// in elevation order (fitted e, descending, top first) whatever their ids; the neighbour below a
/// kept ring is the next kept ring in that order. A new ring is made between each pair, from the
/// points of the UPPER ring of the pair: the lowest kept ring has no ring below it and gets none.
///
/// Methods (M kept rings, N points):
///  - duplicate: every input point twice (2N points) — the output of a network that learned nothing.
///  - midpoint: the input plus, for each point p of a kept ring that has a ring below it, the
///    Cartesian midpoint (p + q) / 2 with q the point of the ring below nearest to p in azimuth.
///  - interp: the input plus, for each such point p (azimuth a, range r_u), a point on the new ring
///    at the same azimuth: r_l = the ring below's range at a, linearly interpolated in azimuth
///    between its two neighbours there (not across a depth jump between them: then the nearer one);
///    the new range is interpolated linearly in elevation between the two kept rings,
///      r = (1 - w) r_u + w r_l,   w = (e_u - e_new) / (e_u - e_l)   (w = 1/2 without a beam table),
///    and the point is placed along the new ring's beam: (r cos a, r sin a, h_new + r tan e_new).
///    Horizontal range, not 3D range, is interpolated: it is the parameter of the beam model, so a
///    vertical surface (walls, poles, car sides) is reproduced exactly.
///    New ring's beam: h_new = (h_u + h_l) / 2 and, without a table, e_new = (e_u + e_l) / 2; with a
///    table (ring ids must then be the original beam ids u, l), e_new = (e_u + e_l) / 2 +
///    T[m] - (T[u] + T[l]) / 2 with m = (u + l) / 2: the dropped beam's place between its neighbours
///    from the table (uneven at the HDL-64E's block boundary), the neighbours' calibration from the scan.
///
/// Not bridging depth discontinuities. A pair (the upper point P_u = (r_u, z_u), the lower ring's
/// range r_l at its azimuth) is continuous when r_l lies between the ranges at which the lower beam
/// meets a vertical and a horizontal plane through P_u, widened by the relative tolerance t:
///      (1 - t) r_flat <= r_l <= (1 + t) r_u,   r_flat = min(r_u, (z_u - h_l) / tan e_l)
/// (r_flat = r_u when the lower beam points up or P_u is above its origin). So every surface facing
/// the sensor between horizontal (ground) and vertical (walls) is bridged; a relative test |r_u - r_l|
/// <= t r_u alone would reject the ground, whose range changes by 2 dE / |e| between kept rings two
/// beams dE apart (8 % to 30 % on the HDL-64E's upper block). Otherwise the pair straddles a depth
/// jump (the upper beam passes over an object to something farther, or hits an overhang): midpoint
/// makes no point; interp places the point at the upper point's range r_u (on the upper point's surface
/// where it is vertical; never in the empty space between the two surfaces).
/// Gaps: when the ring below has no point within the azimuth window of a, no point is made.

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/beam_table.hpp"

namespace pcdist::lidar {

enum class UpsampleMethod { duplicate, interp, midpoint };

/// "duplicate", "interp" or "midpoint".
/// @throws std::invalid_argument "upsample method: expected duplicate, interp or midpoint, got '<name>'".
UpsampleMethod parse_upsample_method(std::string_view name);

/// The name parse_upsample_method accepts.
std::string_view to_string(UpsampleMethod method);

/// Options of upsample_rings.
struct RingUpsampleOptions {
  UpsampleMethod method = UpsampleMethod::interp;
  /// t of the continuity test (see the file comment), relative. 5 %: the HDL-64E's 2 cm range noise
  /// is below 1 % beyond 2 m, and a planar surface facing the sensor needs no margin at all; the
  /// margin is for curved surfaces (car bodies, vegetation) and ground slightly steeper than level.
  double depth_tolerance = 0.05;
  /// A point of the ring below counts only within this azimuth distance (radians). 0.5 deg: about 3
  /// azimuth steps of an HDL-64E at 10 Hz (0.17 deg), so one or two missing returns are bridged and a
  /// longer gap (sky, absorbing or specular surface, the end of a cropped ring) is not.
  double azimuth_window_rad = 0.00872664625997164788;  // 0.5 deg
  /// interp only: when set, the ring ids must be the original beam ids of the full scan (one parity,
  /// every id < beams) and the new ring's elevation follows the table (see the file comment).
  const BeamTable* beams = nullptr;
  /// k of the k x task (2, 4, 8): factor - 1 new rings between each pair of kept rings (duplicate: every point
  /// factor times). New ring j (1 .. k-1) lies t = j / k of the way from the upper ring u to the lower l:
  /// e_j = (1 - t) e_u + t e_l (with a table + T[u + j (l - u) / k] - ((1 - t) T[u] + t T[l])),
  /// h_j = (1 - t) h_u + t h_l, interp's w = t without a table, midpoint's point (1 - t) p + t q, id u + j (l - u) / k.
  /// factor 2 is the file comment's 2x task, bit for bit.
  int factor = 2;
};

/// The upsampled scan.
struct RingUpsampling {
  Cloud points;                       ///< N + new_points by 3: the input (in input order), then the new points
  std::vector<int> ring;              ///< per output point: its ring id (kept and new rings interleave)
  std::vector<Eigen::Index> source;   ///< per output point: the input point it is (or was made from)
  /// per new point (new_points entries): t = j / factor, its place between the upper kept ring (0) and the lower (1);
  /// 0 for duplicate's copies
  std::vector<double> fraction;
  Eigen::Index new_points = 0;        ///< points added (duplicate: (factor - 1) N)
  Eigen::Index interpolated = 0;      ///< interp / midpoint: new points made across a continuous pair
  Eigen::Index discontinuities = 0;   ///< upper points at a depth jump (interp: placed at r_u; midpoint: no point)
  Eigen::Index gaps = 0;              ///< upper points without a point of the ring below in the window: no point
  int kept_rings = 0;                 ///< distinct ring ids in the input
};

/// Upsamples a low-resolution scan 2x in rings with a non-learned baseline (see the file comment
/// for the methods and their formulas).
/// Ring ids (factor 2; for factor k read "one residue mod k" and "k i"): when all input ids have one parity
/// (the original ids of a decimated scan, e.g. 0, 2, 4 or 1, 3, 5) they are kept and a new ring between kept rings u and l gets (u + l) / 2; otherwise
/// (consecutive ids 0, 1, 2, ... as from firing order) kept ring i becomes 2 i and a new ring
/// between kept rings i and j gets i + j (i = 2 i + 1 when i is above j = i + 1). duplicate's copies
/// keep their ring's id (they lie on it).
/// @param points N by 3, a low-resolution scan
/// @param ring per point: its ring id (>= 0), e.g. assign_rings(...).ring
/// @return the input points followed by the new points (new rings from top to bottom, each in the
///   order of its upper ring's points); RingUpsampling::source maps each to an input point.
/// @throws std::invalid_argument naming pcdist::lidar::upsample_rings for an empty cloud, a
///   non-finite coordinate, ring.size() != N, a negative id, depth_tolerance outside [0, 1),
///   azimuth_window_rad outside (0, pi], or, with a table, ids of mixed parity or beyond the table.
/// @note O(N log N). Rings are ordered by lidar::fit_rings' elevations (a ring of 1-2 points or
///   without range spread is fitted with a borrowed beam origin; see fit_rings).
RingUpsampling upsample_rings(const Cloud& points, const std::vector<int>& ring, const RingUpsampleOptions& options = {});

}  // namespace pcdist::lidar
