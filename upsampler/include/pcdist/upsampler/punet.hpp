#pragma once
/// @file punet.hpp
/// PU-Net (Yu, Li, Fu, Cohen-Or, Heng, CVPR 2018), reduced for 2 CPU cores; N points in, 2N out.
///   input     xyz and the config's extra channels (model_input.hpp: interp partner offset, sensor features)
///   SA1..SA4  set abstraction at N, N/2, N/4, N/8 centroids (FPS of the previous level), ball query of
///             radius 0.05, 0.1, 0.2, 0.3 with k = 16 members (PU-Net: 32), shared MLP on
///             [member xyz - centre, member features] (level 1: the extra channels, if any), max over members; MLP widths
///             [16,16,32], [32,32,64], [64,64,128], [128,128,256] (PU-Net: twice these)   B x C_l x N_l
///   FP        levels 2..4 brought back to the N points by IDW of the 3 nearest centroids, each through a
///             pointwise layer of 32 (PU-Net: 64); concatenated with xyz and level 1      B x 131 x N
///   expansion r = 2 branches of shared pointwise MLPs [64, 32] (PU-Net: [256, 128])           B x 32 x N each
///   regression pointwise [32, 3] (PU-Net: [64, 3]): absolute coordinates (base duplicate, as published) or
///             the new point's offset from its interp partner (base interp, model_input.hpp; starts at 0);
///             output row 2i + s is branch s at point i
/// Its published loss is EMD + 0.01 repulsion (objective.hpp).

#include <array>

#include "pcdist/upsampler/patch_model.hpp"

namespace pcdist::upsampler {

struct PuNetImpl : PatchModel {
  explicit PuNetImpl(const UpsamplerConfig& config);
  torch::Tensor forward(const torch::Tensor& input) override;

  static constexpr std::int64_t kMembers = 16;
  static constexpr std::array<double, 4> kRadii{0.05, 0.1, 0.2, 0.3};
  std::vector<std::vector<torch::nn::Conv2d>> sa;  ///< per level, its shared MLP
  std::vector<torch::nn::Conv1d> fp;               ///< levels 2..4
  std::vector<std::vector<torch::nn::Conv1d>> branches;
  torch::nn::Conv1d rec1{nullptr}, rec2{nullptr};
};

}  // namespace pcdist::upsampler
