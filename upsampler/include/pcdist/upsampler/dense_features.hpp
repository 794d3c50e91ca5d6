#pragma once
/// @file dense_features.hpp
/// Dense feature extraction after 3PU (which PU-GAN's generator reuses): a pointwise layer with ReLU, then
/// `blocks` dense blocks, each
///   compress  Conv1d (C_prev -> c), ReLU                                         B x c x N
///   group     kNN in feature space (k), edge features [f_i, f_j - f_i]          B x 2c x N x k
///   layers    L shared MLPs (Conv2d 1x1) with dense connections: layer l sees the edges and every earlier
///             layer's output, adds g channels (ReLU except the last)              B x (2c + l g) x N x k
///   pool      max over the k neighbours of the L layers' outputs, ++ the block's input   B x (c + L g) x N
/// and the output is the concatenation of the first layer's features and every block's output.
/// Simplified from the papers, which this does not claim to match layer for layer: each block's compression
/// sees the previous block's output only (3PU: every earlier feature), every dense layer sees the edge
/// features (PU-GAN: the earlier outputs and f_i), the first layer has a ReLU, and the kNN includes the point
/// itself (edge_conv.hpp's knn_feature_space).
/// Yifan, Wu, Öztireli, Sorkine-Hornung, "Patch-based Progressive 3D Point Set Upsampling", CVPR 2019, section 3.2.

#include <cstdint>
#include <vector>

#include <torch/torch.h>

namespace pcdist::upsampler {

struct DenseFeaturesOptions {
  std::int64_t in_channels = 3;  ///< per-point input channels: xyz, then any extra ones (model_input.hpp)
  std::int64_t first = 24;   ///< width of the first pointwise layer (3PU: 24)
  std::int64_t blocks = 2;   ///< dense blocks (3PU: 4)
  std::int64_t compress = 24;///< c (3PU: 24)
  std::int64_t growth = 12;  ///< g (3PU: 12; PU-GAN: 24)
  std::int64_t layers = 3;   ///< L (3PU: 3)
  std::int64_t k = 8;        ///< neighbours (3PU: 16)
};

struct DenseFeaturesImpl : torch::nn::Module {
  explicit DenseFeaturesImpl(const DenseFeaturesOptions& options);
  /// @param points B x in_channels x N (xyz first) @return B x out_channels x N
  torch::Tensor forward(const torch::Tensor& points);

  DenseFeaturesOptions options;
  std::int64_t out_channels = 0;
  torch::nn::Conv1d first{nullptr};
  std::vector<torch::nn::Conv1d> compress;
  std::vector<std::vector<torch::nn::Conv2d>> layers;
};
TORCH_MODULE(DenseFeatures);

}  // namespace pcdist::upsampler
