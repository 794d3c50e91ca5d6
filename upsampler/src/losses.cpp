#include "pcdist/upsampler/losses.hpp"

#include <exception>
#include <stdexcept>

#include <fmt/format.h>
#include <omp.h>


namespace pcdist::upsampler {

LossOptions training_loss(const std::string& metric, const UpsamplerConfig& config) {
  const auto& spec = metrics::find_metric(metric);
  LossOptions o;
  o.metric = metric;
  if (spec.option("projections")) o.options["projections"] = std::int64_t{config.swd_projections};
  if (spec.option("regularized")) o.options["regularized"] = true;
  return o;
}

double metric_loss(const Cloud& x, const Cloud& y, const LossOptions& o, CloudGradient* gradient) {
  auto r = metrics::find_metric(o.metric).evaluate(x, y, metrics::MetricOptions(o.options), {.gradient_x = gradient != nullptr});
  if (gradient) *gradient = std::move(r.gradient_x);
  return r.value;
}

Cloud to_cloud(const torch::Tensor& batch, std::int64_t b) {
  const auto t = batch[b].detach().to(torch::kFloat).contiguous();
  Cloud c(t.size(0), 3);
  std::copy(t.data_ptr<float>(), t.data_ptr<float>() + t.numel(), c.data());
  return c;
}

torch::Tensor MetricLossFunction::forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& prediction,
                                          const torch::Tensor& target, const LossOptions& o) {
  if (prediction.dim() != 3 || prediction.size(2) != 3 || target.dim() != 3 || target.size(2) != 3 ||
      prediction.size(0) != target.size(0))
    throw std::invalid_argument("point_cloud_loss: prediction and target must be B x M x 3 and B x K x 3");
  const auto batch = prediction.size(0);
  if (batch < 1) throw std::invalid_argument("point_cloud_loss: empty batch");
  const bool need_grad = prediction.requires_grad();
  auto grad = torch::zeros({batch, prediction.size(1), 3}, torch::kFloat);
  std::vector<double> values(static_cast<std::size_t>(batch));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(batch));
  std::vector<Cloud> xs, ys;
  for (std::int64_t b = 0; b < batch; ++b) xs.push_back(to_cloud(prediction, b)), ys.push_back(to_cloud(target, b));
#pragma omp parallel
  {
    // The metrics open their own OpenMP regions sized by omp_get_max_threads(); inside this region that
    // would still report the outer count while a nested team has 1 thread (pcdist::metrics' brute-force
    // nearest neighbours then reads per-thread buffers that were never filled). One thread per patch here.
    omp_set_num_threads(1);
#pragma omp for schedule(dynamic, 1)
  for (std::int64_t b = 0; b < batch; ++b) {
    try {
      CloudGradient gb;
      values[static_cast<std::size_t>(b)] =
          metric_loss(xs[static_cast<std::size_t>(b)], ys[static_cast<std::size_t>(b)], o, need_grad ? &gb : nullptr);
      if (need_grad) std::copy(gb.data(), gb.data() + gb.size(), grad[b].data_ptr<float>());
    } catch (...) {
      errors[static_cast<std::size_t>(b)] = std::current_exception();
    }
  }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  double sum = 0;
  for (double v : values) sum += v;
  ctx->saved_data["gradient"] = grad.to(prediction.dtype()) / static_cast<double>(batch);
  return torch::tensor(sum / static_cast<double>(batch), prediction.options().requires_grad(false));
}

torch::autograd::tensor_list MetricLossFunction::backward(torch::autograd::AutogradContext* ctx,
                                                          torch::autograd::tensor_list grad_output) {
  const auto g = ctx->saved_data["gradient"].toTensor() * grad_output[0];
  return {g, torch::Tensor(), torch::Tensor()};
}

torch::Tensor point_cloud_loss(const torch::Tensor& prediction, const torch::Tensor& target, const LossOptions& o) {
  (void)metrics::find_metric(o.metric).resolve(o.options);  // bad options throw here, not inside the OpenMP loop
  return MetricLossFunction::apply(prediction, target.detach(), o);
}

}  // namespace pcdist::upsampler
