#include "pcdist/upsampler/losses.hpp"

#include <exception>
#include <stdexcept>

#include <fmt/format.h>
#include <omp.h>

#include "pcdist/metrics/auction_emd.hpp"
#include "pcdist/metrics/chamfer.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/sliced_gromov_wasserstein.hpp"
#include "pcdist/metrics/sliced_wasserstein.hpp"

namespace pcdist::upsampler {

double metric_loss(const Cloud& x, const Cloud& y, const LossOptions& o, CloudGradient* gradient) {
  const bool g = gradient != nullptr;
  auto take = [&](auto&& result) {
    if (g) *gradient = std::move(result.gradient);
    return result.value;
  };
  switch (o.kind) {
    case LossKind::cd: {
      metrics::ChamferOptions co;
      co.compute_gradient = g;
      return take(metrics::chamfer(x, y, co));
    }
    case LossKind::emd: {
      metrics::AuctionEmdOptions eo;
      eo.compute_gradient = g;
      eo.relative_gap = o.emd_relative_gap;
      return take(metrics::auction_emd(x, y, eo));
    }
    case LossKind::swd: {
      metrics::SlicedWassersteinOptions so;
      so.projections = o.projections;
      so.seed = o.seed;
      so.p = 1;
      so.compute_gradient = g;
      return take(metrics::sliced_wasserstein(x, y, so));
    }
    case LossKind::sinkhorn: {
      metrics::SinkhornOptions so;
      so.compute_gradient = g;
      auto r = metrics::sinkhorn(x, y, so);
      if (g) *gradient = std::move(r.gradient);
      return r.regularized_value;
    }
    case LossKind::sgw: {
      metrics::SlicedGromovWassersteinOptions so;
      so.projections = o.projections;
      so.seed = o.seed;
      so.compute_gradient = g;
      return take(metrics::sliced_gromov_wasserstein(x, y, so));
    }
  }
  throw std::invalid_argument("metric_loss: unknown loss");
}

Cloud to_cloud(const torch::Tensor& batch, std::int64_t b) {
  const auto t = batch[b].detach().to(torch::kFloat).contiguous();
  Cloud c(t.size(0), 3);
  std::copy(t.data_ptr<float>(), t.data_ptr<float>() + t.numel(), c.data());
  return c;
}

torch::Tensor MetricLossFunction::forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& prediction,
                                          const torch::Tensor& target, std::int64_t kind, std::int64_t projections,
                                          std::int64_t seed, double emd_relative_gap) {
  if (prediction.dim() != 3 || prediction.size(2) != 3 || target.dim() != 3 || target.size(2) != 3 ||
      prediction.size(0) != target.size(0))
    throw std::invalid_argument("point_cloud_loss: prediction and target must be B x M x 3 and B x K x 3");
  const auto batch = prediction.size(0);
  if (batch < 1) throw std::invalid_argument("point_cloud_loss: empty batch");
  LossOptions o;
  o.kind = static_cast<LossKind>(kind);
  o.projections = static_cast<int>(projections);
  o.seed = static_cast<std::uint64_t>(seed);
  o.emd_relative_gap = emd_relative_gap;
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
  return {g, torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
}

torch::Tensor point_cloud_loss(const torch::Tensor& prediction, const torch::Tensor& target, const LossOptions& o) {
  return MetricLossFunction::apply(prediction, target.detach(), static_cast<std::int64_t>(o.kind),
                                   static_cast<std::int64_t>(o.projections), static_cast<std::int64_t>(o.seed),
                                   o.emd_relative_gap);
}

}  // namespace pcdist::upsampler
