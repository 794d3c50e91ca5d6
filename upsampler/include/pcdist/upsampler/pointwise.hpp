#pragma once
/// @file pointwise.hpp
/// The shared per-point layer of every patch network: a 1x1 convolution, the same linear map applied to each
/// point (Conv1d on B x C x N) or to each point's neighbour (Conv2d on B x C x N x k).

#include <cstdint>

#include <torch/torch.h>

namespace pcdist::upsampler {

inline torch::nn::Conv1d pointwise(std::int64_t in, std::int64_t out) {
  return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, 1));
}

inline torch::nn::Conv2d pointwise_grouped(std::int64_t in, std::int64_t out) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1));
}

}  // namespace pcdist::upsampler
