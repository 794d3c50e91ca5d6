#pragma once
/// @file objective.hpp
/// The training objective of every model on one batch (prediction B x 2N x 3, target B x 2N x 3, both in the
/// input's normalised frame):
///   points, fcae  the loss metric (losses.hpp), any metric of metric_specs()
///   punet         EMD + 0.01 L_rep (k 4, h 0.03): PU-Net's alpha = 0.01 and h = 0.03
///   3pu           the counter-outlier Chamfer distance, delta = kTruncationDelta
///   pugan         EMD + 0.1 L_uni + 0.01 L_rep + 0.005 L_gan: PU-GAN's lambda_rec 100, lambda_uni 10,
///                 lambda_gan 0.5 divided by 100, plus PU-Net's repulsion
/// (baseline_losses.hpp for the terms). A GAN also has the discriminator's objective, minimised in its own step.

#include <map>
#include <string>

#include <torch/torch.h>

#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

/// 3PU's truncation threshold in squared normalised units: a prediction farther than 0.1 patch radii
/// from every target point (or a target point that far from every prediction) is an outlier. 3PU states
/// no value for lidar patches; this one is an assumption, fixed before any training.
inline constexpr double kTruncationDelta = 0.01;

struct Objective {
  torch::Tensor total;                  ///< what the generator's optimiser minimises (0-dim)
  std::map<std::string, double> terms;  ///< each weighted term's value, by name (for the log)
};

/// The generator objective of `model` (by model.config.model). `loss` is the metric term (for the
/// baselines: their published_loss with its training defaults).
Objective generator_objective(PatchModel& model, const torch::Tensor& prediction, const torch::Tensor& target,
                              const LossOptions& loss);

/// The discriminator's LSGAN objective on real targets and detached predictions; only for models with a
/// discriminator. @throws std::logic_error otherwise.
torch::Tensor discriminator_objective(PatchModel& model, const torch::Tensor& prediction, const torch::Tensor& target);

}  // namespace pcdist::upsampler
