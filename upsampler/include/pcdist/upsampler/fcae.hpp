#pragma once
/// @file fcae.hpp
/// PointNetFCAE, the PointNet autoencoder the paper uses to motivate the SWD loss (after Achlioptas,
/// Diamanti, Mitliagkas, Guibas, "Learning Representations and Generative Models for 3D Point Clouds",
/// ICML 2018): a patch of P = 2 n points (n = config.patch_points) in, P points out.
///   encoder  pointwise [64, 128, 128] + ReLU, max-pool over the points: a 128-d code  (Achlioptas:
///            [64, 128, 128, 256, 128] with batch norm)                                 B x 128
///   decoder  fully connected [256, 256] + ReLU, then 256 -> 3 P                          B x P x 3
/// The decoder's output rows are free (no row belongs to an input point): only set losses (CD, EMD, SWD)
/// compare it with the input.

#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

struct PointNetFcaeImpl : PatchModel {
  explicit PointNetFcaeImpl(const UpsamplerConfig& config);
  /// @param input B x 2n x 3 @return B x 2n x 3
  torch::Tensor forward(const torch::Tensor& input) override;

  torch::nn::Conv1d enc1{nullptr}, enc2{nullptr}, enc3{nullptr};
  torch::nn::Linear dec1{nullptr}, dec2{nullptr}, dec3{nullptr};
};

}  // namespace pcdist::upsampler
