#pragma once
/// @file scan_evaluation.hpp
/// Every score of one upsampled scan against its ground truth, in metres (docs/evaluation.md): the
/// distances (CD squared, HD, EMD, SWD), F-score per tau, recall on the ground truth's dropped and kept
/// rings, the range-image MAE, voxel overlap and the number of points per ring. Nothing is normalised: all
/// scores are in the sensor frame's metres, so no quantity of the ground truth is used to scale anything.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/evaluate/precision_recall.hpp"
#include "pcdist/evaluate/range_comparison.hpp"
#include "pcdist/evaluate/ring_split.hpp"
#include "pcdist/evaluate/scanline_fidelity.hpp"
#include "pcdist/evaluate/voxel_overlap.hpp"

namespace pcdist::evaluate {

struct EvaluationOptions {
  std::vector<double> taus{0.05, 0.1, 0.2};  ///< F-score / recall thresholds, metres
  double voxel_m = 0.1;                      ///< voxel edge for voxel_overlap
  /// EMD needs equal sizes: n = min(#prediction, #truth), capped at emd_points when that is > 0; a side with
  /// more than n points is subsampled to n (equal_size_sample). 0 (the default): full size. A cap floors
  /// whole-scan scores: two independent 8192-point subsamples of one street scan are ~0.66 m apart in EMD.
  /// Full size costs ~0.9 s on an 18652-point KITTI-like crop against its interpolated upsampling (one
  /// thread), against ~0.3 s at 8192.
  Eigen::Index emd_points = 0;
  int swd_projections = 100;                 ///< SWD: p = 1, L directions from `seed`
  std::uint64_t seed = 0;
  lidar::RangeImageOptions range_image{};    ///< 64 x 2048, full circle; height grows to the ring count
  /// range_mae_all_pixels: ranges beyond it count as empty pixels (TULIP's max-range rule); 0 (default): no rule
  double range_max_m = 0.0;
};

/// Which points are scored (patch protocol: the interior of a ball; nullptr members: every point).
/// Nearest neighbours are always searched among ALL points of the other cloud, so a scored point near the
/// border finds its true neighbour outside the patch.
struct ScoredPoints {
  const std::vector<char>* prediction = nullptr;
  const std::vector<char>* truth = nullptr;
};

struct ScanEvaluation {
  Eigen::Index prediction_points = 0, truth_points = 0;  ///< scored points
  double cd = 0.0;   ///< mean_p min_t d^2 + mean_t min_p d^2, m^2
  double hd = 0.0;   ///< max(max_p min_t d, max_t min_p d), m
  double emd = 0.0;  ///< auction EMD (relative gap 1e-3) on the equal-size subsamples, m
  Eigen::Index emd_points = 0;
  double emd_gap_bound = 0.0;
  double swd = 0.0;  ///< sliced W1, m
  std::vector<double> taus;
  std::vector<PrecisionRecall> fscore;                 ///< per tau
  std::vector<std::optional<double>> dropped_recall;   ///< per tau, on the dropped rings' truth points
  std::vector<std::optional<double>> kept_recall;      ///< per tau, on the kept rings' truth points
  Eigen::Index dropped_points = 0, kept_points = 0;    ///< scored truth points of each part
  int dropped_rings = 0, kept_rings = 0;
  RangeComparison range;
  VoxelOverlap voxel;
  std::vector<long long> truth_per_ring, prediction_per_ring;  ///< scored points per ground-truth ring id
  double kept_ring_balance = 0.0;     ///< prediction / truth points on the kept rings (duplicate input: 2)
  double dropped_ring_balance = 0.0;  ///< the same on the dropped rings (duplicate input: about 0)
  /// Scan-line fidelity (scanline_fidelity.hpp) of the scored predicted points, in beam spacings, the beams
  /// fitted to the ground truth: all of them, and those whose nearest ground-truth line is a dropped ring
  /// (the new rings). Empty when fewer than 2 rings could be fitted (or no point falls on a dropped ring).
  std::optional<FidelityResult> fidelity, dropped_fidelity;
};

/// Scores `prediction` against `truth`.
/// @param prediction N by 3, metres, sensor frame (any size, no ring ids needed: points are assigned to the
///   truth's rings by nearest_rings)
/// @param truth M by 3 with ring ids `truth_ring` and the kept/dropped `split` (ring_split.hpp)
/// @throws std::invalid_argument for empty or non-finite clouds, mismatched sizes, bad options.
/// @note O((N + M) log M) plus the auction on n points (~0.9 s on a 19k-point crop on one core; see emd_points).
ScanEvaluation evaluate_scan(const Cloud& prediction, const Cloud& truth, const std::vector<int>& truth_ring,
                             const RingSplit& split, const EvaluationOptions& options = {},
                             const ScoredPoints& scored = {});

/// The JSON keys of the contract: cd, hd, emd, emd_points, swd, fscore {tau: {precision, recall, f}},
/// dropped_rings / kept_rings {recall {tau: r}, rings, points}, range_mae (cells hit in both),
/// range_mae_all_pixels (every pixel, empty = 0: TULIP/ILN), range_image {...},
/// voxel {size_m, iou, precision, recall, f1, ...}, ring_balance {kept, dropped, per_ring [...]}.
/// Tau keys are printed with "{}" (0.05, 0.1, 0.2).
nlohmann::json to_json(const ScanEvaluation& e);

/// The "conventions" object: units, squared or not, normalisation, taus, voxel size, sampling, masking.
nlohmann::json conventions(const EvaluationOptions& options, const std::string& split_method,
                           const std::string& masking);

/// The rows of `c` whose flag in `select` is set, in order; `c` itself when select is null.
Cloud scored_rows(const Cloud& c, const std::vector<char>* select);

/// `cloud` itself when it has at most n rows, else metrics::subsample(cloud, n, seed). Both sides of a pair use
/// the same seed: two clouds of the same size get the same rows, so a scan against itself scores 0 and a copy
/// corrupted in place (row i moved) stays paired row by row. (Independent subsamples of one 20k-point KITTI
/// scan to 4096 points are 0.66 m apart in EMD: sampling noise larger than every corruption it should see.)
Cloud equal_size_sample(const Cloud& cloud, Eigen::Index n, std::uint64_t seed);

/// "0.1" for 0.1: the key of a tau in the JSON objects.
std::string tau_key(double tau);

}  // namespace pcdist::evaluate
