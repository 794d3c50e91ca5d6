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
  /// Sinkhorn iterations at the target blur per solve: a case that does not converge within them reports
  /// no divergence (null) rather than an unconverged number.
  int sinkhorn_max_iterations = 1000;
};

/// Every metric for one case: evaluate_scan's JSON plus "sinkhorn_divergence" (debiased, m^2) and "sgw" (m^4),
/// both on the subsamples; `scored` as in evaluate_scan (patch protocol). Sinkhorn runs at the metric's
/// default blur (0.1 m, "sinkhorn_epsilon" = 0.02 m^2) with sinkhorn_max_iterations: "sinkhorn_converged"
/// says whether it converged, and "sinkhorn_divergence" is null when it did not (on 2048-point subsamples
/// of a KITTI scan a dense solve at this blur does not converge within 10000 iterations, 75 s).
nlohmann::json calibrate_case(const Cloud& prediction, const Cloud& truth, const std::vector<int>& truth_ring,
                              const RingSplit& split, const CalibrationOptions& options, const ScoredPoints& scored = {});

}  // namespace pcdist::evaluate
