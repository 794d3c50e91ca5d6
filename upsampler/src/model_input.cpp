#include "pcdist/upsampler/model_input.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace pcdist::upsampler {

std::int64_t extra_channels(const UpsamplerConfig& config) { return input_channels(config) - 3; }

ModelInput split_model_input(const UpsamplerConfig& config, const torch::Tensor& input, std::string_view model,
                             std::int64_t min_points) {
  const auto D = input_channels(config);
  if (input.dim() != 3 || input.size(2) != D || input.size(1) < min_points)
    throw std::invalid_argument(fmt::format("pcdist::upsampler::{}: input must be B x N x {} with N >= {} (xyz{}{}), got {}", model, D,
                                            min_points, config.base == "interp" ? " ++ interp partner" : "",
                                            config.sensor_features ? " ++ sensor direction, log distance" : "",
                                            fmt::join(input.sizes(), " x ")));
  const auto all = input.to(torch::kFloat).contiguous();
  ModelInput out;
  out.xyz = D == 3 ? all : all.narrow(2, 0, 3).contiguous();
  std::vector<torch::Tensor> extra;
  if (config.base == "interp") {
    out.partner = all.narrow(2, 3, 3).contiguous();
    extra.push_back(out.partner - out.xyz);
  }
  if (config.sensor_features) extra.push_back(all.narrow(2, D - 4, 4));
  if (!extra.empty()) out.extra = torch::cat(extra, 2).transpose(1, 2);
  return out;
}

torch::Tensor channels_first(const ModelInput& input) {
  return input.extra.defined() ? torch::cat({input.xyz.transpose(1, 2), input.extra}, 1) : input.xyz.transpose(1, 2);
}

torch::Tensor place_on_base(const UpsamplerConfig& config, const ModelInput& input, const torch::Tensor& raw) {
  if (config.base != "interp") return raw;
  const auto B = input.xyz.size(0), N = input.xyz.size(1);
  return torch::stack({input.xyz, input.partner + raw.reshape({B, N, 2, 3}).select(2, 1)}, 2).reshape({B, 2 * N, 3});
}

void start_at_base(const UpsamplerConfig& config, torch::nn::Conv1d& last) {
  if (config.base != "interp") return;
  torch::NoGradGuard no_grad;
  last->weight.zero_();
  last->bias.zero_();
}

}  // namespace pcdist::upsampler
