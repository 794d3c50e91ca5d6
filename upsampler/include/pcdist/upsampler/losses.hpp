#pragma once
/// @file losses.hpp
/// Training losses as torch::autograd::Functions over pcdist::metrics: the forward pass calls the metric
/// for the value, the backward pass returns the metric's analytic gradient d value / d prediction. One
/// implementation of every metric serves training and evaluation.

#include <cstdint>

#include <torch/torch.h>

#include "pcdist/cloud.hpp"
#include "pcdist/upsampler/config.hpp"

namespace pcdist::upsampler {

struct LossOptions {
  LossKind kind = LossKind::swd;
  int projections = 100;        ///< swd, sgw: L directions
  std::uint64_t seed = 0;       ///< swd, sgw: directions from random_directions(L, seed) (training: new per step)
  double emd_relative_gap = 1e-3;  ///< emd: auction stopping gap (AuctionEmdOptions::relative_gap)
};

/// The metric between one predicted and one target cloud, and optionally its gradient w.r.t. `x`.
/// cd: chamfer (squared, sum of the two means); emd: auction EMD (Euclidean, #X = #Y); swd: sliced W1
/// (p = 1, the paper's loss); sinkhorn: the regularised OT_eps (whose gradient the metric returns);
/// sgw: sliced Gromov-Wasserstein (#X = #Y).
/// @param x #X by 3 (prediction), @param y #Y by 3 (target)
double metric_loss(const Cloud& x, const Cloud& y, const LossOptions& options, CloudGradient* gradient = nullptr);

/// The autograd Function: forward(pred B x M x 3, target B x K x 3) = (1/B) sum_b metric(pred_b, target_b)
/// (a 0-dim tensor of pred's dtype); backward = grad_out * gradient_b / B for pred, nothing for target.
/// Patches run in parallel (OpenMP); each metric is deterministic, so the result is too.
struct MetricLossFunction : torch::autograd::Function<MetricLossFunction> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& prediction,
                               const torch::Tensor& target, std::int64_t kind, std::int64_t projections,
                               std::int64_t seed, double emd_relative_gap);
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grad_output);
};

/// MetricLossFunction::apply with the options unpacked.
torch::Tensor point_cloud_loss(const torch::Tensor& prediction, const torch::Tensor& target, const LossOptions& options);

/// A B x N x 3 float tensor's patch b as a Cloud (copy).
Cloud to_cloud(const torch::Tensor& batch, std::int64_t b);

}  // namespace pcdist::upsampler
