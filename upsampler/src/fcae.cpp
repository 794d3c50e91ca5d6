#include "pcdist/upsampler/fcae.hpp"
#include "pcdist/upsampler/pointwise.hpp"

#include <fmt/format.h>

namespace pcdist::upsampler {
PointNetFcaeImpl::PointNetFcaeImpl(const UpsamplerConfig& c) : PatchModel(c) {
  if (c.patch_points < 1) throw std::invalid_argument("pcdist::upsampler::PointNetFcae: patch_points must be >= 1");
  enc1 = register_module("enc1", pointwise(3, 64));
  enc2 = register_module("enc2", pointwise(64, 128));
  enc3 = register_module("enc3", pointwise(128, 128));
  dec1 = register_module("dec1", torch::nn::Linear(128, 256));
  dec2 = register_module("dec2", torch::nn::Linear(256, 256));
  dec3 = register_module("dec3", torch::nn::Linear(256, 3 * 2 * c.patch_points));
}

torch::Tensor PointNetFcaeImpl::forward(const torch::Tensor& input) {
  const auto P = 2 * config.patch_points;
  if (input.dim() != 3 || input.size(2) != 3 || input.size(1) != P)
    throw std::invalid_argument(fmt::format("pcdist::upsampler::PointNetFcae: input must be B x {} x 3 (the patch to reconstruct)", P));
  const auto x = input.to(torch::kFloat).transpose(1, 2);
  const auto code = std::get<0>(torch::relu(enc3(torch::relu(enc2(torch::relu(enc1(x)))))).max(2));  // B x 128
  return dec3(torch::relu(dec2(torch::relu(dec1(code))))).view({input.size(0), P, 3});
}

}  // namespace pcdist::upsampler
