#include "pcdist/upsampler/pu3.hpp"
#include "pcdist/upsampler/pointwise.hpp"

namespace pcdist::upsampler {
Pu3Impl::Pu3Impl(const UpsamplerConfig& c) : PatchModel(c) {
  features = register_module("features", DenseFeatures(DenseFeaturesOptions{}));
  expand1 = register_module("expand1", pointwise(features->out_channels + 1, 64));
  expand2 = register_module("expand2", pointwise(64, 32));
  rec = register_module("rec", pointwise(32, 3));
  torch::NoGradGuard no_grad;
  rec->weight.mul_(0.1);  // start near the duplicated input
  rec->bias.zero_();
}

torch::Tensor Pu3Impl::forward(const torch::Tensor& input) {
  if (input.dim() != 3 || input.size(2) != 3 || input.size(1) < 1)
    throw std::invalid_argument("pcdist::upsampler::Pu3: input must be B x N x 3 with N >= 1");
  const auto xyz = input.to(torch::kFloat).contiguous();
  const auto B = xyz.size(0), N = xyz.size(1);
  const auto f = features(xyz.transpose(1, 2));  // B x F x N
  const auto duplicated = f.repeat_interleave(2, 2);  // column 2i + s: point i
  const auto code = torch::tensor({-1.0f, 1.0f}).repeat({N}).view({1, 1, 2 * N}).expand({B, 1, 2 * N});
  const auto e = torch::relu(expand2(torch::relu(expand1(torch::cat({duplicated, code}, 1)))));
  return rec(e).transpose(1, 2) + xyz.repeat_interleave(2, 1);
}

}  // namespace pcdist::upsampler
