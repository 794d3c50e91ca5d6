#pragma once
/// @file calibration.hpp
/// Metric calibration: the score every metric gives to known corruptions of a ground-truth scan — the input
/// duplicated, the range-interpolation baseline, elevation jitter of 1/4, 1/2 and 1 beam spacing, points
/// spread uniformly between the lines, one ring missing, every dropped ring shifted by half a spacing. It
/// shows which metrics reward scan-line structure and which tolerate scatter between lines.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/evaluate/scan_evaluation.hpp"
#include "pcdist/lidar/decimation.hpp"

namespace pcdist::evaluate {

struct CalibrationCase {
  std::string name;         ///< short key, e.g. "jitter_0.25"
  std::string description;  ///< one line for the table
  Cloud points;             ///< the corrupted scan, metres
};

/// The corruptions of `truth` (ring ids `truth_ring`, 2x decimation keeping `keep`), in table order:
/// truth (the reference: every distance 0), duplicate, midpoint, interp (lidar::upsample_rings on the kept
/// rings), jitter_0.25 / jitter_0.5 / jitter_1 (perturb::elevation_jitter), spread (perturb::spread_between_lines),
/// ring_missing (perturb::remove_ring of the median-elevation ring), dropped_shifted (perturb::shift_rings of
/// the dropped rings by 0.5 spacing). Random ones use `seed`.
/// @throws as the functions it calls (fewer than 2 rings, bad ids, ...).
std::vector<CalibrationCase> calibration_cases(const Cloud& truth, const std::vector<int>& truth_ring,
                                               lidar::KeepRings keep, std::uint64_t seed);

struct CalibrationOptions {
  EvaluationOptions evaluation;       ///< taus, voxel, EMD subsample size, SWD directions, seed
  /// Sinkhorn divergence and SGW need O(n^2) time or equal sizes: both sides are subsampled to
  /// min(#scored prediction, #scored truth, ot_points) (equal_size_sample, seed + 2 on both sides).
  Eigen::Index ot_points = 2048;
};

/// Every metric for one case: evaluate_scan's JSON plus "sinkhorn_divergence" (debiased, m^2) and "sgw" (m^4),
/// both on the subsamples; `scored` as in evaluate_scan (patch protocol). The Sinkhorn blur is the median
/// spacing of the ground truth's subsample (median_spacing; "sinkhorn_blur", "sinkhorn_epsilon" = 2 blur^2):
/// a 2048-point subsample of a street scan has points ~0.5-1 m apart, where the default 0.1 m blur asks for an
/// almost exact transport plan that 10000 dense iterations do not reach (75 s per case, not converged).
nlohmann::json calibrate_case(const Cloud& prediction, const Cloud& truth, const std::vector<int>& truth_ring,
                              const RingSplit& split, const CalibrationOptions& options, const ScoredPoints& scored = {});

/// The median over the points of `cloud` of the distance to its nearest other point (brute force, O(n^2));
/// 0 for fewer than 2 points.
double median_spacing(const Cloud& cloud);

}  // namespace pcdist::evaluate
