#pragma once
/// @file rings.hpp
/// Ring (scan line) assignment for spinning-lidar scans: from the firing order of the points, or —
/// when the order is lost — from their elevations, calibrated against the scan, and matched to the
/// beams of a BeamTable.
///
/// Geometry used throughout: a beam b with elevation e_b whose origin sits h_b above the sensor
/// frame's origin (HDL-64E beams are not fired from the centre) hits at horizontal range
/// r = hypot(x, y) the height z = h_b + r tan(e_b). Measured on the eight KITTI scans, this line
/// fits every ring to < 1 mm, with h ~ 0.20 m (upper block) and ~ 0.12 m (lower block): the naive
/// sensor-frame elevation atan2(z, r) is off by h/r (2.3 deg at 5 m, several beam spacings).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/beam_table.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::lidar {

/// A ring per point.
struct RingAssignment {
  std::vector<int> ring;              ///< per point, in [0, rings)
  int rings = 0;                      ///< number of rings found (rings with no point do not count)
  std::vector<Eigen::Index> points;   ///< per ring: its number of points
  std::vector<int> beam;              ///< per ring: its beam in a BeamTable, when matched (else empty)
};

/// Where each laser's sweep starts and which way azimuth runs, for rings_from_firing_order.
struct FiringOrderOptions {
  /// Azimuth atan2(y, x) at which every ring's sweep starts. KITTI: 0 (the scan is triggered
  /// when the sensor faces forward), so azimuth is measured in [0, 2 pi) from +x.
  double start_azimuth_rad = 0.0;
  /// true when azimuth decreases along a ring (measured on KITTI: it increases, ~0.18 deg a point).
  bool azimuth_decreases = false;
  /// A drop of more than this in the measured azimuth starts the next ring. Within a KITTI ring
  /// backward steps are < 0.001 deg; between rings the drop is >= 2 deg (one 1-point ring) and
  /// usually ~ 360 deg.
  double jump_rad = 0.0174532925199432957692;  // 1 deg
};

/// Rings from the order of the points: each ring is a contiguous run in which the azimuth
/// (measured from start_azimuth_rad in [0, 2 pi), in the sweep direction) grows; a drop by more
/// than jump_rad starts the next ring. Ring ids in order of appearance (KITTI: top beam first).
/// @param points N by 3, in firing order
/// @note With atan2's (-pi, pi] the seam sits behind the sensor and, on a scan cropped to the
///   front sector, every ring would be split at +-40 deg and glued to the next: measure azimuth
///   from the sweep's start. A ring that is entirely absent is not counted (rings < beams).
///   Cannot split two rings when the next ring's first point comes later in azimuth than the
///   previous ring's last one (never happens on the KITTI front crop). O(N).
/// @throws std::invalid_argument for an empty cloud or a non-finite coordinate or option.
RingAssignment rings_from_firing_order(const Cloud& points, const FiringOrderOptions& options = {});

/// The line z = offset + r tan(elevation) fitted to a ring's points (least squares in z).
struct RingFit {
  double elevation_rad = 0.0;
  double offset_m = 0.0;     ///< the beam origin's height above the sensor frame's origin
  double rms_m = 0.0;        ///< rms residual in z
  Eigen::Index points = 0;
};

/// Fits every ring of `rings` (see RingFit). Rings with fewer than 3 points or without spread in
/// range borrow the offset of the nearest ring (by id) that has a fit and solve for the elevation.
std::vector<RingFit> fit_rings(const Cloud& points, const RingAssignment& rings);

/// Matches rings to beams: rings sorted by elevation (descending) go to strictly increasing beams
/// (a monotone, injective alignment found by dynamic programming) minimising
/// sum (e_ring - e_beam - delta)^2, with one global offset delta searched in [-max_offset, max_offset].
/// @param ring_elevation_rad one per ring
/// @param[out] offset_rad the delta found (optional)
/// @return beam per ring
/// @throws std::invalid_argument if there are more rings than beams.
std::vector<int> match_rings_to_beams(const std::vector<double>& ring_elevation_rad, const BeamTable& table,
                                      double max_offset_rad = 0.0174532925199432957692,
                                      double* offset_rad = nullptr);

/// Options of rings_from_elevation.
struct ElevationOptions {
  /// true: find the scan's own beams first (see rings_from_elevation), then match them to the table.
  /// false: naive binning, each point to the table beam nearest to atan2(z - vertical_offset_m, r).
  bool calibrate = true;
  double vertical_offset_m = 0.0;     ///< beam-origin height for calibrate = false
  double max_offset_m = 0.4;          ///< search range of beam-origin heights, [-max, max]
  double offset_step_m = 0.005;
  double bin_rad = 0.000349065850398865915;  ///< elevation histogram bin (0.02 deg)
  double min_separation_rad = 0.00261799387799149437;  ///< two beams are at least this apart (0.15 deg)
  int min_peak_points = 8;            ///< a beam needs this many points at its peak
  int refinement_iterations = 3;      ///< assign / refit rounds after peak finding
};

/// Rings from elevations only (point order is not used).
/// Calibrated (default), per scan: (1) a Hough vote over (beam-origin height h, elevation e):
/// for every h on a grid each point votes for e = atan2(z - h, r); a beam's points all collapse onto
/// one (h_b, e_b) cell. (2) Peaks of max_h votes, at least min_separation apart, are the scan's beams.
/// (3) Points go to the beam with the smallest angular residual |atan2(z - h_b, r) - e_b|, beams are
/// refitted (fit_rings) and points reassigned a few times. (4) The beams found are matched to the
/// table (match_rings_to_beams). Rings are numbered by elevation, descending; `beam` holds the match.
/// Naive (calibrate = false): ring = beam = nearest table beam of atan2(z - vertical_offset_m, r);
/// rings = table.beams() (rings without points included, points[r] = 0).
/// @note O(N * offsets) for the vote (N = 20k, 161 offsets: a few tens of ms). Thread safe.
/// @throws std::invalid_argument for an empty cloud, non-finite coordinates, a bad table or options,
///   or std::runtime_error when no beam can be found.
RingAssignment rings_from_elevation(const Cloud& points, const BeamTable& table, const ElevationOptions& options = {});

/// Matches firing-order rings to the table's beams: fit_rings, then match_rings_to_beams.
/// @return `rings` with `beam` filled.
RingAssignment with_beams(const Cloud& points, RingAssignment rings, const BeamTable& table);

/// How well two assignments of the same points agree.
struct RingAgreement {
  Eigen::Index points = 0;
  Eigen::Index same_beam = 0;   ///< points whose beam (beam[ring[i]]) is the same in both
  double beam_fraction = 0.0;   ///< same_beam / points
  /// Fraction of points whose ring in `b` is the ring of `b` most of their `a` ring's points have:
  /// agreement of the partitions into rings, independent of any table.
  double partition_fraction = 0.0;
};

/// Compares two assignments of the same cloud. beam_fraction needs both `beam` vectors (else 0).
/// @throws std::invalid_argument if the assignments cover different numbers of points.
RingAgreement ring_agreement(const RingAssignment& a, const RingAssignment& b);

/// The ring column of a point file: the extra named "ring", rounded, as a RingAssignment with
/// ids as stored (rings = max id + 1). Returns an empty assignment (rings = 0) if there is none.
/// @throws std::runtime_error for a negative or non-integer ring value.
RingAssignment rings_from_column(const Eigen::MatrixXf& extras, const std::vector<std::string>& names);

/// Where ring ids come from, for the commands that need them (decimate, patches).
enum class RingSource {
  automatic,     ///< the file's "ring" column if it has one, else firing order
  column,        ///< the file's "ring" column (an error if there is none)
  firing_order,  ///< rings_from_firing_order
  elevation,     ///< rings_from_elevation against the table; ids are the matched beams
};

/// "auto", "column", "order", "elevation"; throws std::invalid_argument otherwise.
RingSource parse_ring_source(std::string_view name);

/// Ring ids for a point file from `source` (see RingSource).
/// @throws std::runtime_error for RingSource::column on a file without a "ring" column; as the
///   functions it calls otherwise.
RingAssignment assign_rings(const PointFile& file, RingSource source, const BeamTable& table = hdl64());

}  // namespace pcdist::lidar
