#pragma once
/// @file objective.hpp
/// The training objective of every model on one batch (prediction B x 2N x 3, target B x 2N x 3, both in the
/// input's normalised frame):
///   points, fcae  the loss metric (losses.hpp), any metric of metric_specs()
///   punet         EMD + 0.01 L_rep (k 4, h 0.03): PU-Net's alpha = 0.01 and h = 0.03
///   3pu           the counter-outlier Chamfer distance, relative threshold kCounterOutlierFactor
///   pugan         EMD + 0.1 L_uni + 0.01 L_rep + 0.005 L_gan: PU-GAN's lambda_rec 100, lambda_uni 10 (for the
///                 uniform term of its released code, baseline_losses.hpp), lambda_gan 0.5, divided by 100;
///                 the repulsion is PU-Net's (PU-GAN's code uses a hinge form at weight 1 / 100 of EMD's)
/// (baseline_losses.hpp for the terms). A GAN also has the discriminator's objective, minimised in its own step
/// (training.cpp: one discriminator step per generator step, at a tenth of the learning rate, as PU-GAN).

#include <map>
#include <string>

#include <torch/torch.h>

#include "pcdist/upsampler/losses.hpp"
#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

/// 3PU's counter-outlier threshold, relative (truncated_chamfer): a point whose squared nearest distance
/// exceeds this factor times its side's mean is an outlier. 3PU's released training code sets the factor per
/// 2x level, large for the first; one 2x unit here uses 100, so only gross outliers are cut. (A first run with
/// an absolute threshold of 0.01 squared patch radii cut the dropped-ring targets, whose distance to the kept
/// rings is 0.14-0.2 patch radii, and was stopped after 5 of 12 epochs; it is not in the results.)
inline constexpr double kCounterOutlierFactor = 100.0;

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
