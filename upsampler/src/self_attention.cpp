#include "pcdist/upsampler/self_attention.hpp"

#include <algorithm>

namespace pcdist::upsampler {

SelfAttentionImpl::SelfAttentionImpl(std::int64_t c) {
  const auto c4 = std::max<std::int64_t>(1, c / 4);
  query = register_module("query", torch::nn::Conv1d(torch::nn::Conv1dOptions(c, c4, 1)));
  key = register_module("key", torch::nn::Conv1d(torch::nn::Conv1dOptions(c, c4, 1)));
  value = register_module("value", torch::nn::Conv1d(torch::nn::Conv1dOptions(c, c, 1)));
  gamma = register_parameter("gamma", torch::zeros({1}));
}

torch::Tensor SelfAttentionImpl::forward(const torch::Tensor& x) {
  const auto a = torch::softmax(torch::bmm(query(x).transpose(1, 2), key(x)), 2);  // B x P x P
  return gamma * torch::bmm(value(x), a.transpose(1, 2)) + x;
}

}  // namespace pcdist::upsampler
