#pragma once
/// @file patch_model.hpp
/// What every trainable patch network of the suite is: a torch module mapping a batch of normalised
/// patches to their 2x upsampled (or, for the autoencoder, reconstructed) points, built from an
/// UpsamplerConfig whose `model` field names the architecture:
///   points  the reference network (network.hpp)
///   punet   PU-Net (punet.hpp)            3pu  one 2x unit of 3PU (pu3.hpp)
///   pugan   PU-GAN's generator and discriminator (pugan.hpp)
///   fcae    the PointNet autoencoder PointNetFCAE (fcae.hpp): 2N points in, 2N points out
/// Checkpoints store the configuration, so load_model (checkpoint.hpp) rebuilds the right one.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "pcdist/upsampler/config.hpp"

namespace pcdist::upsampler {

struct PatchModel : torch::nn::Module {
  explicit PatchModel(const UpsamplerConfig& c) : config(c) {}
  /// @param input B x N x input_channels(config) (for fcae: B x 2N x 3, the patch to reconstruct)
  /// @return B x 2N x 3, normalised like the input
  virtual torch::Tensor forward(const torch::Tensor& input) = 0;
  /// The parameters the upsampling objective optimises (all of them, except a GAN's discriminator).
  virtual std::vector<torch::Tensor> generator_parameters() { return parameters(); }
  /// A GAN's discriminator, null for every other model.
  virtual torch::nn::Module* discriminator() { return nullptr; }
  /// Discriminator scores (B) of B x P x 3 patches; only for models with a discriminator.
  virtual torch::Tensor discriminate(const torch::Tensor& /*points*/) {
    throw std::logic_error("PatchModel::discriminate: this model has no discriminator");
  }

  UpsamplerConfig config;
};
using PatchModelPtr = std::shared_ptr<PatchModel>;

/// The model `config.model` (one of model_names(), config.hpp) names, freshly initialised (from torch's global seed).
/// @throws std::invalid_argument for a configuration check_config (config.hpp) refuses.
PatchModelPtr make_model(const UpsamplerConfig& config);

}  // namespace pcdist::upsampler
