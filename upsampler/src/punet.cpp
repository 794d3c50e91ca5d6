#include "pcdist/upsampler/punet.hpp"
#include "pcdist/upsampler/pointwise.hpp"

#include <fmt/format.h>

#include "pcdist/upsampler/grouping.hpp"
#include "pcdist/upsampler/interpolation.hpp"
#include "pcdist/upsampler/model_input.hpp"

namespace pcdist::upsampler {
namespace {
constexpr std::array<std::array<std::int64_t, 3>, 4> kSaWidths{{{16, 16, 32}, {32, 32, 64}, {64, 64, 128}, {128, 128, 256}}};
constexpr std::int64_t kFpWidth = 32, kBranchHidden = 64, kBranchOut = 32, kRecHidden = 32;
}  // namespace

PuNetImpl::PuNetImpl(const UpsamplerConfig& c) : PatchModel(c) {
  std::int64_t in = extra_channels(c);  // level 1 sees the member offsets and the input's extra channels
  for (std::size_t l = 0; l < kSaWidths.size(); ++l) {
    std::vector<torch::nn::Conv2d> mlp;
    std::int64_t width = 3 + in;
    for (std::size_t j = 0; j < 3; ++j) {
      mlp.push_back(register_module(fmt::format("sa{}_{}", l + 1, j), pointwise_grouped(width, kSaWidths[l][j])));
      width = kSaWidths[l][j];
    }
    sa.push_back(std::move(mlp));
    in = width;
    if (l > 0) fp.push_back(register_module(fmt::format("fp{}", l + 1), pointwise(width, kFpWidth)));
  }
  const std::int64_t embedded = 3 + kSaWidths[0][2] + 3 * kFpWidth;
  for (int s = 0; s < 2; ++s)
    branches.push_back({register_module(fmt::format("branch{}_0", s), pointwise(embedded, kBranchHidden)),
                        register_module(fmt::format("branch{}_1", s), pointwise(kBranchHidden, kBranchOut))});
  rec1 = register_module("rec1", pointwise(kBranchOut, kRecHidden));
  rec2 = register_module("rec2", pointwise(kRecHidden, 3));
  start_at_base(c, rec2);
}

torch::Tensor PuNetImpl::forward(const torch::Tensor& input) {
  const auto in = split_model_input(config, input, "PuNet", 8);
  const auto& xyz = in.xyz;
  const auto B = xyz.size(0), N = xyz.size(1);
  auto level_xyz = xyz;                   // B x N_l x 3
  torch::Tensor level_features = in.extra;  // B x C_l x N_l (level 0: the extra channels, if any)
  std::vector<torch::Tensor> embedded{xyz.transpose(1, 2)};
  for (std::size_t l = 0; l < sa.size(); ++l) {
    const auto m = l == 0 ? N : std::max<std::int64_t>(1, level_xyz.size(1) / 2);
    const auto centres = l == 0 ? level_xyz : gather_rows(level_xyz, sample_farthest(level_xyz, m));  // B x m x 3
    const auto members = ball_query(centres, level_xyz, kRadii[l], kMembers);                          // B x m x k
    const auto offsets = gather_columns(level_xyz.transpose(1, 2), members) - centres.transpose(1, 2).unsqueeze(3);
    auto h = level_features.defined() ? torch::cat({offsets, gather_columns(level_features, members)}, 1) : offsets;
    for (auto& layer : sa[l]) h = torch::relu(layer(h));
    level_features = std::get<0>(h.max(3));  // B x C x m
    level_xyz = centres;
    if (l == 0) embedded.push_back(level_features);
    else embedded.push_back(torch::relu(fp[l - 1](interpolate_features(level_features, xyz, level_xyz))));
  }
  const auto f = torch::cat(embedded, 1);  // B x 131 x N
  std::vector<torch::Tensor> expanded;
  for (auto& branch : branches) expanded.push_back(torch::relu(branch[1](torch::relu(branch[0](f)))));
  const auto e = torch::stack(expanded, 3).reshape({B, expanded[0].size(1), 2 * N});  // column 2i + s: branch s
  return place_on_base(config, in, rec2(torch::relu(rec1(e))).transpose(1, 2));
}

}  // namespace pcdist::upsampler
