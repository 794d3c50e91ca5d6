#include "pcdist/upsampler/self_attention.hpp"

#include <algorithm>
#include <vector>

namespace pcdist::upsampler {

SelfAttentionImpl::SelfAttentionImpl(std::int64_t c) {
  const auto c4 = std::max<std::int64_t>(1, c / 4);
  query = register_module("query", torch::nn::Conv1d(torch::nn::Conv1dOptions(c, c4, 1)));
  key = register_module("key", torch::nn::Conv1d(torch::nn::Conv1dOptions(c, c4, 1)));
  value = register_module("value", torch::nn::Conv1d(torch::nn::Conv1dOptions(c, c, 1)));
  gamma = register_parameter("gamma", torch::zeros({1}));
}

torch::Tensor SelfAttentionImpl::forward(const torch::Tensor& x) {
  // One patch at a time: its P x P matrix (16 MB at P = 2048) stays below the allocator's mmap threshold
  // (runtime.hpp, keep_freed_memory) and is reused every step; the batch's B x P x P would be mapped afresh.
  const auto q = query(x).transpose(1, 2), k = key(x), v = value(x);  // B x P x C/4, B x C/4 x P, B x C x P
  std::vector<torch::Tensor> out;
  out.reserve(static_cast<std::size_t>(x.size(0)));
  for (std::int64_t b = 0; b < x.size(0); ++b) {
    const auto a = torch::softmax(torch::mm(q[b], k[b]), 1);  // P x P
    out.push_back(torch::mm(v[b], a.t()));
  }
  return gamma * torch::stack(out) + x;
}

}  // namespace pcdist::upsampler
