#include "pcdist/upsampler/pu3.hpp"
#include "pcdist/upsampler/pointwise.hpp"
#include "pcdist/upsampler/model_input.hpp"

namespace pcdist::upsampler {
Pu3Impl::Pu3Impl(const UpsamplerConfig& c) : PatchModel(c) {
  features = register_module("features", DenseFeatures(DenseFeaturesOptions{.in_channels = input_channels(c)}));
  expand1 = register_module("expand1", pointwise(features->out_channels + 1, 64));
  expand2 = register_module("expand2", pointwise(64, 32));
  rec = register_module("rec", pointwise(32, 3));
  torch::NoGradGuard no_grad;
  rec->weight.mul_(0.1);  // start near the duplicated input
  rec->bias.zero_();
  start_at_base(c, rec);
}

torch::Tensor Pu3Impl::forward(const torch::Tensor& input) {
  const auto in = split_model_input(config, input, "Pu3");
  const auto& xyz = in.xyz;
  const auto B = xyz.size(0), N = xyz.size(1);
  const auto f = features(channels_first(in));  // B x F x N
  const auto duplicated = f.repeat_interleave(2, 2);  // column 2i + s: point i
  const auto code = torch::tensor({-1.0f, 1.0f}).repeat({N}).view({1, 1, 2 * N}).expand({B, 1, 2 * N});
  const auto e = torch::relu(expand2(torch::relu(expand1(torch::cat({duplicated, code}, 1)))));
  const auto offsets = rec(e).transpose(1, 2);
  return config.base == "interp" ? place_on_base(config, in, offsets) : offsets + xyz.repeat_interleave(2, 1);
}

}  // namespace pcdist::upsampler
