#pragma once
/// @file losses.hpp
/// Training losses as torch::autograd::Functions over the metric specs (pcdist/metrics/metric_spec.hpp):
/// the forward pass evaluates the metric for the value, the backward pass returns the metric's analytic
/// gradient d value / d prediction. Any metric of metric_specs() is a loss; one implementation of every
/// metric serves training, evaluation, the CLI and the Python binding.

#include <cstdint>
#include <map>
#include <string>

#include <torch/torch.h>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/upsampler/config.hpp"

namespace pcdist::upsampler {

struct LossOptions {
  std::string metric = "swd";  ///< a metric_specs() name
  std::map<std::string, metrics::OptionValue> options;  ///< over the metric's defaults (seed: new per step)
};

/// The loss the trainer uses for `metric`: its defaults, with `projections` = config.swd_projections
/// where the metric has that option, and Sinkhorn's `regularized` value (OT_eps, whose gradient the
/// metric returns). @throws std::invalid_argument for an unknown metric.
LossOptions training_loss(const std::string& metric, const UpsamplerConfig& config);

/// The metric between one predicted and one target cloud, and optionally its gradient w.r.t. `x`.
/// @param x #X by 3 (prediction), @param y #Y by 3 (target)
double metric_loss(const Cloud& x, const Cloud& y, const LossOptions& options, CloudGradient* gradient = nullptr);

/// The autograd Function: forward(pred B x M x 3, target B x K x 3) = (1/B) sum_b metric(pred_b, target_b)
/// (a 0-dim tensor of pred's dtype); backward = grad_out * gradient_b / B for pred, nothing for target.
/// Patches run in parallel (OpenMP); each metric is deterministic, so the result is too.
struct MetricLossFunction : torch::autograd::Function<MetricLossFunction> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& prediction,
                               const torch::Tensor& target, const LossOptions& options);
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grad_output);
};

/// MetricLossFunction::apply.
torch::Tensor point_cloud_loss(const torch::Tensor& prediction, const torch::Tensor& target, const LossOptions& options);

/// A B x N x 3 float tensor's patch b as a Cloud (copy).
Cloud to_cloud(const torch::Tensor& batch, std::int64_t b);

}  // namespace pcdist::upsampler
