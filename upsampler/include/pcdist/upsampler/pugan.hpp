#pragma once
/// @file pugan.hpp
/// PU-GAN (Li, Li, Fu, Cohen-Or, Heng, "PU-GAN: a Point Cloud Upsampling Adversarial Network", ICCV 2019),
/// reduced for 2 CPU cores; N points in (xyz and the extra channels of model_input.hpp), 2N out.
/// Generator
///   features   dense feature extraction as 3PU (dense_features.hpp, the same reduced widths), then a
///              pointwise layer to C = 64 (PU-GAN: 648 -> 128)                                  B x 64 x N
///   up-down-up F_up = Up1(F); dF = F - Down(F_up); output F_up + Up2(dF)                        B x 64 x 2N
///              Up:   duplicate each point's features (column 2i + s: copy s), append its cell of a 1 x 2
///                    grid ((-0.2, 0) or (0.2, 0)), self-attention (self_attention.hpp), pointwise [64, 64]
///              Down: each point's 2 copies side by side (B x 128 x N), pointwise [64, 64]
///   regression pointwise [32, 3] (PU-GAN: [64, 3]): absolute coordinates (PU-GAN generates extra points and
///              keeps r N by FPS; here exactly 2N); base interp: row 2i + 1 = partner i + offset, starting at 0
///              (model_input.hpp)
/// Discriminator
///   pointwise [32, 64]; max-pool, the global feature ++ each point's; pointwise 64 (PU-GAN: none, the
///   attention sees the 128 channels); self-attention; pointwise 128 (PU-GAN: [128, 256]); max-pool;
///   linear [64, 1] (PU-GAN: [256, 1]): one score per patch (no sigmoid: LSGAN)
/// Its published objective is LSGAN + EMD + uniform (+ repulsion), objective.hpp.

#include "pcdist/upsampler/dense_features.hpp"
#include "pcdist/upsampler/patch_model.hpp"
#include "pcdist/upsampler/self_attention.hpp"

namespace pcdist::upsampler {

/// PU-GAN's feature-expansion unit, 2x: B x C x N -> B x C x 2N.
struct UpFeatureImpl : torch::nn::Module {
  explicit UpFeatureImpl(std::int64_t channels);
  torch::Tensor forward(const torch::Tensor& features);
  SelfAttention attention{nullptr};
  torch::nn::Conv1d mlp1{nullptr}, mlp2{nullptr};
};
TORCH_MODULE(UpFeature);

struct PuGanDiscriminatorImpl : torch::nn::Module {
  PuGanDiscriminatorImpl();
  /// @param points B x P x 3 @return B scores
  torch::Tensor forward(const torch::Tensor& points);
  torch::nn::Conv1d point1{nullptr}, point2{nullptr}, mix{nullptr}, wide{nullptr};
  SelfAttention attention{nullptr};
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(PuGanDiscriminator);

struct PuGanImpl : PatchModel {
  explicit PuGanImpl(const UpsamplerConfig& config);
  torch::Tensor forward(const torch::Tensor& input) override;
  std::vector<torch::Tensor> generator_parameters() override;
  torch::nn::Module* discriminator() override { return critic.ptr().get(); }
  torch::Tensor discriminate(const torch::Tensor& points) override { return critic(points); }

  DenseFeatures features{nullptr};
  torch::nn::Conv1d reduce{nullptr}, down1{nullptr}, down2{nullptr}, rec1{nullptr}, rec2{nullptr};
  UpFeature up1{nullptr}, up2{nullptr};
  PuGanDiscriminator critic{nullptr};
};

}  // namespace pcdist::upsampler
