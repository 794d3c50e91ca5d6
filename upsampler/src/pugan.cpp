#include "pcdist/upsampler/pugan.hpp"
#include "pcdist/upsampler/pointwise.hpp"
#include "pcdist/upsampler/model_input.hpp"

namespace pcdist::upsampler {
namespace {
constexpr std::int64_t kChannels = 64;
}  // namespace

UpFeatureImpl::UpFeatureImpl(std::int64_t c) {
  attention = register_module("attention", SelfAttention(c + 2));
  mlp1 = register_module("mlp1", pointwise(c + 2, c));
  mlp2 = register_module("mlp2", pointwise(c, c));
}

torch::Tensor UpFeatureImpl::forward(const torch::Tensor& f) {
  const auto B = f.size(0), N = f.size(2);
  const auto grid = torch::tensor({-0.2f, 0.0f, 0.2f, 0.0f}).view({2, 2}).t();  // 2 (x, y) x 2 cells
  const auto code = grid.repeat({1, N}).unsqueeze(0).expand({B, 2, 2 * N});  // column 2i + s: cell s
  const auto x = attention(torch::cat({f.repeat_interleave(2, 2), code}, 1));
  return torch::relu(mlp2(torch::relu(mlp1(x))));
}

PuGanDiscriminatorImpl::PuGanDiscriminatorImpl() {
  point1 = register_module("point1", pointwise(3, 32));
  point2 = register_module("point2", pointwise(32, 64));
  mix = register_module("mix", pointwise(128, 64));
  attention = register_module("attention", SelfAttention(64));
  wide = register_module("wide", pointwise(64, 128));
  fc1 = register_module("fc1", torch::nn::Linear(128, 64));
  fc2 = register_module("fc2", torch::nn::Linear(64, 1));
}

torch::Tensor PuGanDiscriminatorImpl::forward(const torch::Tensor& points) {
  const auto x = points.to(torch::kFloat).transpose(1, 2);  // B x 3 x P
  const auto h = torch::leaky_relu(point2(torch::leaky_relu(point1(x), 0.2)), 0.2);  // B x 64 x P
  const auto global = std::get<0>(h.max(2, /*keepdim=*/true)).expand_as(h);
  const auto m = attention(torch::leaky_relu(mix(torch::cat({h, global}, 1)), 0.2));
  const auto g = std::get<0>(torch::leaky_relu(wide(m), 0.2).max(2));  // B x 128
  return fc2(torch::leaky_relu(fc1(g), 0.2)).squeeze(1);
}

PuGanImpl::PuGanImpl(const UpsamplerConfig& c) : PatchModel(c) {
  features = register_module("features", DenseFeatures(DenseFeaturesOptions{.in_channels = input_channels(c)}));
  reduce = register_module("reduce", pointwise(features->out_channels, kChannels));
  up1 = register_module("up1", UpFeature(kChannels));
  up2 = register_module("up2", UpFeature(kChannels));
  down1 = register_module("down1", pointwise(2 * kChannels, kChannels));
  down2 = register_module("down2", pointwise(kChannels, kChannels));
  rec1 = register_module("rec1", pointwise(kChannels, 32));
  rec2 = register_module("rec2", pointwise(32, 3));
  critic = register_module("discriminator", PuGanDiscriminator());
  start_at_base(c, rec2);
}

std::vector<torch::Tensor> PuGanImpl::generator_parameters() {
  std::vector<torch::Tensor> out;
  for (const auto& item : named_parameters())
    if (item.key().rfind("discriminator.", 0) != 0) out.push_back(item.value());
  return out;
}

torch::Tensor PuGanImpl::forward(const torch::Tensor& input) {
  const auto in = split_model_input(config, input, "PuGan");
  const auto& xyz = in.xyz;
  const auto B = xyz.size(0), N = xyz.size(1);
  const auto f = torch::relu(reduce(features(channels_first(in))));  // B x C x N
  const auto f_up = up1(f);                                            // B x C x 2N
  const auto pairs = f_up.view({B, kChannels, N, 2}).permute({0, 3, 1, 2}).reshape({B, 2 * kChannels, N});
  const auto f_down = torch::relu(down2(torch::relu(down1(pairs))));
  const auto out = f_up + up2(f - f_down);
  return place_on_base(config, in, rec2(torch::relu(rec1(out))).transpose(1, 2));
}

}  // namespace pcdist::upsampler
