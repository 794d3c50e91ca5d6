#include "pcdist/upsampler/dense_features.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/upsampler/edge_conv.hpp"
#include "pcdist/upsampler/grouping.hpp"

namespace pcdist::upsampler {

DenseFeaturesImpl::DenseFeaturesImpl(const DenseFeaturesOptions& o) : options(o) {
  if (o.in_channels < 1 || o.first < 1 || o.blocks < 1 || o.compress < 1 || o.growth < 1 || o.layers < 1 || o.k < 1)
    throw std::invalid_argument("pcdist::upsampler::DenseFeatures: every width and count must be >= 1");
  first = register_module("first", torch::nn::Conv1d(torch::nn::Conv1dOptions(o.in_channels, o.first, 1)));
  std::int64_t previous = o.first;
  out_channels = o.first;
  for (std::int64_t b = 0; b < o.blocks; ++b) {
    compress.push_back(register_module(fmt::format("compress{}", b), torch::nn::Conv1d(torch::nn::Conv1dOptions(previous, o.compress, 1))));
    std::vector<torch::nn::Conv2d> block;
    for (std::int64_t l = 0; l < o.layers; ++l)
      block.push_back(register_module(fmt::format("dense{}_{}", b, l),
                                      torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * o.compress + l * o.growth, o.growth, 1))));
    layers.push_back(std::move(block));
    previous = o.compress + o.layers * o.growth;
    out_channels += previous;
  }
}

torch::Tensor DenseFeaturesImpl::forward(const torch::Tensor& points) {
  auto f = torch::relu(first(points));
  std::vector<torch::Tensor> outputs{f};
  auto previous = f;
  for (std::size_t b = 0; b < layers.size(); ++b) {
    const auto x = torch::relu(compress[b](previous));  // B x c x N
    const auto idx = knn_feature_space(x, options.k);   // B x N x k
    const auto xj = gather_columns(x, idx);             // B x c x N x k
    const auto xi = x.unsqueeze(3).expand_as(xj);
    std::vector<torch::Tensor> dense{xi, xj - xi};
    std::vector<torch::Tensor> grown;
    for (std::size_t l = 0; l < layers[b].size(); ++l) {
      auto y = layers[b][l](torch::cat(dense, 1));
      if (l + 1 < layers[b].size()) y = torch::relu(y);
      dense.push_back(y);
      grown.push_back(y);
    }
    const auto pooled = std::get<0>(torch::cat(grown, 1).max(3));  // B x L g x N
    previous = torch::cat({pooled, x}, 1);
    outputs.push_back(previous);
  }
  return torch::cat(outputs, 1);
}

}  // namespace pcdist::upsampler
