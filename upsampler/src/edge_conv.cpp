#include "pcdist/upsampler/edge_conv.hpp"

#include <algorithm>
#include <cmath>

namespace pcdist::upsampler {

torch::Tensor knn_feature_space(const torch::Tensor& features, std::int64_t k) {
  torch::NoGradGuard no_grad;
  const auto x = features.detach();
  const auto n = x.size(2);
  k = std::min(k, n);
  const auto xt = x.transpose(1, 2);                       // B x N x C
  const auto sq = (xt * xt).sum(2, /*keepdim=*/true);      // B x N x 1
  const auto d = sq + sq.transpose(1, 2) - 2 * torch::bmm(xt, x);  // B x N x N
  return std::get<1>(d.topk(k, /*dim=*/2, /*largest=*/false, /*sorted=*/true));
}

EdgeConvImpl::EdgeConvImpl(std::int64_t in, std::int64_t out, std::int64_t k_)
    : in_channels(in), out_channels(out), k(k_) {
  // Kaiming-uniform-like init over the 2 C_in fan-in (as torch's Conv2d 1x1 would do).
  const double bound = 1.0 / std::sqrt(static_cast<double>(2 * in));
  theta = register_parameter("theta", torch::empty({out, 2 * in}).uniform_(-bound, bound));
  bias = register_parameter("bias", torch::empty({out}).uniform_(-bound, bound));
}

torch::Tensor EdgeConvImpl::forward(const torch::Tensor& x) {
  const auto b = x.size(0), n = x.size(2);
  const auto idx = knn_feature_space(x, k);  // B x N x k
  const auto kk = idx.size(2);
  const auto wa = theta.narrow(1, 0, in_channels), wb = theta.narrow(1, in_channels, in_channels);
  const auto p = torch::matmul(wa - wb, x);  // B x C_out x N
  const auto q = torch::matmul(wb, x);       // B x C_out x N
  const auto qj = q.gather(2, idx.reshape({b, 1, n * kk}).expand({b, out_channels, n * kk})).view({b, out_channels, n, kk});
  const auto qmax = std::get<0>(qj.max(3));
  return torch::leaky_relu(p + qmax + bias.view({1, out_channels, 1}), kEdgeConvSlope);
}

torch::Tensor EdgeConvImpl::forward_naive(const torch::Tensor& x) {
  const auto b = x.size(0), c = x.size(1), n = x.size(2);
  const auto idx = knn_feature_space(x, k);
  const auto kk = idx.size(2);
  auto out = torch::empty({b, out_channels, n}, x.options());
  for (std::int64_t s = 0; s < b; ++s)
    for (std::int64_t i = 0; i < n; ++i) {
      const auto xi = x[s].select(1, i);  // C
      torch::Tensor best;
      for (std::int64_t t = 0; t < kk; ++t) {
        const auto xj = x[s].select(1, idx[s][i][t].item<std::int64_t>());
        const auto edge = torch::cat({xi, xj - xi});  // 2C
        const auto h = torch::leaky_relu(torch::mv(theta, edge) + bias, kEdgeConvSlope);
        best = t == 0 ? h : torch::maximum(best, h);
      }
      out[s].select(1, i).copy_(best);
    }
  (void)c;
  return out;
}

}  // namespace pcdist::upsampler
