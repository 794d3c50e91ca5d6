#pragma once
/// @file self_attention.hpp
/// The self-attention unit of PU-GAN (after SAGAN, Zhang et al. 2019): over the P points of a feature map x,
///   q = W_q x, k = W_k x (C/4 channels), v = W_v x (C channels), A = softmax_rows(q^T k) (P x P),
///   y = gamma (v A^T) + x, gamma a learned scalar starting at 0 (the unit starts as the identity).
/// @note O(P^2) memory per patch (the attention matrix), computed one patch of the batch at a time.

#include <cstdint>

#include <torch/torch.h>

namespace pcdist::upsampler {

struct SelfAttentionImpl : torch::nn::Module {
  explicit SelfAttentionImpl(std::int64_t channels);
  /// @param x B x C x P @return B x C x P
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::Conv1d query{nullptr}, key{nullptr}, value{nullptr};
  torch::Tensor gamma;
};
TORCH_MODULE(SelfAttention);

}  // namespace pcdist::upsampler
