#pragma once
/// @file evaluation.hpp
/// Scoring upsampled patches: CD, HD, EMD, SWD (docs/metrics.md; pcdist::metrics, the same code as the
/// losses), normalised and in metres, plus scan-line fidelity and coverage (pcdist/evaluate/scanline_fidelity.hpp).
/// "Normalised" is the frame of the network's input: every patch (prediction and target alike) is mapped by
/// its input's normaliser (input_normalizer.hpp: centroid and radius of the n input points, PatchPair's
/// centre and scale), so the network is never told where the target is, and a score in metres is the
/// normalised score times that input radius. Torch-free interface.

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/evaluate/scanline_fidelity.hpp"
#include "pcdist/upsampler/dataset.hpp"

namespace pcdist::upsampler {

using evaluate::BeamLines;
using evaluate::beam_lines_from_scan;
using evaluate::coverage;
using evaluate::scanline_fidelity;

struct PatchScores {
  double cd = 0, hd = 0, emd = 0, swd = 0;          ///< normalised patch coordinates
  double cd_m = 0, hd_m = 0, emd_m = 0, swd_m = 0;  ///< metres (cd: m^2 = cd * scale^2; others * scale; scale: the input's)
  double fidelity = 0, off_line = 0;                ///< scan-line fidelity (beams given), beam spacings
  double coverage = 0;                              ///< fraction of target points covered
  /// At 0.1 m (in metres): F-score, and the recall of the target's kept-ring rows (0 .. n-1) and dropped-ring
  /// rows (n .. 2n-1, lidar::Patch::full): the fraction of them with a predicted point within 0.1 m.
  double f_01 = 0, kept_recall_01 = 0, dropped_recall_01 = 0;
  double uniform = 0, uniform_target = 0;           ///< PU-GAN's uniform term (baseline_losses.hpp) of prediction and target
};

/// Scores a prediction against its target. cd squared; emd auction (relative gap 1e-3) with #pred = #target;
/// swd p = 1, L = 100, seed 0 (fixed: every model is scored on the same directions). Metres: cd_m = cd scale^2,
/// the others times scale; fidelity is measured on InputNormalizer{centre, scale}.invert(prediction).
/// @param prediction, target normalised, #prediction = #target = 2n
/// @param centre, scale the input's normaliser (PatchPair::centre, PatchPair::scale), metres
/// F-score and line recalls by brute-force nearest neighbours in metres; uniform terms on the normalised clouds.
/// @param beams if null, fidelity and coverage are not computed (validation during training)
/// @throws std::invalid_argument from pcdist::metrics for empty, non-finite or unequal-size clouds
PatchScores score_patch(const Cloud& prediction, const Cloud& target, const Eigen::Vector3d& centre, double scale,
                        const BeamLines* beams);

struct EvalOptions {
  std::string model;             ///< MODEL.pt (open_upsampler, open_upsampler.hpp); empty with baseline = true
  std::string expect_config;     ///< if set, the model must have this configuration
  DataSpec data;
  std::string split = "val";     ///< "val" (held-out scans), "train" or "all"
  int patches_per_scan = 0;      ///< 0: the model configuration's val_patches_per_scan
  std::uint64_t seed = 12345;    ///< patch draws (the same for every model)
  bool baseline = false;         ///< score "input duplicated" (RingBaselineUpsampler, duplicate) instead of a model
  std::int64_t baseline_points = 256;  ///< n for the baseline when no model gives it
  std::string dump_dir;          ///< if set: input_K / output_K / target_K .xyz (metres) of patch dump_patch
  int dump_patch = 0;
  int threads = 0;
};

/// Evaluates a model (or the baseline) on the patches of a split: make_pairs (dataset.hpp) draws the pairs of
/// the upsampler's n (UpsamplerInfo::patch_points; baseline_points for one of any n), its upsample_pair gets
/// each pair's input (normalised by the input alone, as in `upsample run` and training) and its output is
/// scored against the target normalised the same way. An upsampler of whole scans only (the ring refiner) is
/// refused with std::invalid_argument. dump_dir: input.xyz holds the input's scan
/// rows as they are, output.xyz and target.xyz are mapped back to metres with the input's normaliser.
/// @return {"model", "loss", "config", "data", "split", "splits" ({"file_hash", "train", "validation"}), "patches", "per_patch": [...], "overall": {mean of every
///   score}, "definitions": {...}}
nlohmann::json evaluate_model(const EvalOptions& options);

}  // namespace pcdist::upsampler
