#pragma once
/// @file edge_conv.hpp
/// EdgeConv (DGCNN): y_i = max_{j in kNN(i)} LeakyReLU(Theta [x_i, x_j - x_i] + b), the kNN graph
/// recomputed from the input features of every layer.

#include <cstdint>

#include <torch/torch.h>

namespace pcdist::upsampler {

/// Indices of the k nearest neighbours in feature space (squared Euclidean; each point is its own
/// nearest neighbour). @param features B x C x N, @return B x N x k (long), no gradient.
/// @note O(B N^2 C) time and O(B N^2) memory (one pairwise-distance matrix per patch).
torch::Tensor knn_feature_space(const torch::Tensor& features, std::int64_t k);

/// EdgeConv layer, C_in -> C_out, k neighbours (k is capped at N).
/// Implementation: Theta [x_i, x_j - x_i] = (Theta_a - Theta_b) x_i + Theta_b x_j, and LeakyReLU is
/// increasing, so max_j act(P_i + Q_j + b) = act(P_i + b + max_j Q_j) with P = (Theta_a - Theta_b) x,
/// Q = Theta_b x: the edge tensor (B x 2C_in x N x k) is never formed. Exact (tested against the naive
/// edge-feature loop); there is no normalisation between the linear map and the max that would break it.
/// Wang, Sun, Liu, Sarma, Bronstein, Solomon, "Dynamic Graph CNN for Learning on Point Clouds", ACM TOG 2019.
struct EdgeConvImpl : torch::nn::Module {
  EdgeConvImpl(std::int64_t in_channels, std::int64_t out_channels, std::int64_t k);
  /// @param x B x C_in x N @return B x C_out x N
  torch::Tensor forward(const torch::Tensor& x);
  /// The same layer computed the naive way (edge features, linear map, max over k); for tests.
  torch::Tensor forward_naive(const torch::Tensor& x);

  std::int64_t in_channels, out_channels, k;
  torch::Tensor theta;  ///< C_out x 2 C_in: [Theta_a | Theta_b]
  torch::Tensor bias;   ///< C_out
};
TORCH_MODULE(EdgeConv);

/// The LeakyReLU slope of EdgeConv (DGCNN: 0.2).
inline constexpr double kEdgeConvSlope = 0.2;

}  // namespace pcdist::upsampler
