#pragma once
/// @file model_input.hpp
/// What every 2x patch network reads and where its new points start from, the same for all of them (the
/// reference network, PU-Net, 3PU, PU-GAN), so that a comparison can give each model the same input and base:
///   input  B x N x input_channels(config) (network_input, network.hpp): xyz, then for base interp each point's
///          interp partner, then with sensor_features the direction (s - p) / |s - p| and log |s - p| to the sensor
///   extra  the per-point channels a model sees beside its coordinates:
///          (partner - xyz) for base interp ++ the 4 sensor channels                          B x E x N
///   base   duplicate: the model's output as it is (each architecture's own: absolute points or offsets on the
///          duplicated input); interp: output row 2i = input point i, row 2i + 1 = partner i + the model's
///          row 2i + 1 read as an offset (its row 2i is not used). A model whose last layer starts at 0 is then
///          exactly the interp baseline before training.

#include <cstdint>
#include <string_view>

#include <torch/torch.h>

#include "pcdist/upsampler/config.hpp"

namespace pcdist::upsampler {

struct ModelInput {
  torch::Tensor xyz;      ///< B x N x 3, float, contiguous
  torch::Tensor partner;  ///< B x N x 3, the interp partners (base interp; undefined otherwise)
  torch::Tensor extra;    ///< B x E x N, E = extra_channels(config) (undefined when E = 0)
};

/// E = input_channels(config) - 3: 3 for base interp, plus 4 with sensor_features.
std::int64_t extra_channels(const UpsamplerConfig& config);

/// Splits a network input into its parts.
/// @throws std::invalid_argument naming `model` unless input is B x N x input_channels(config) with N >= min_points.
ModelInput split_model_input(const UpsamplerConfig& config, const torch::Tensor& input, std::string_view model,
                             std::int64_t min_points = 1);

/// xyz ++ extra, channels first: B x (3 + E) x N (the first layer's input of a pointwise network).
torch::Tensor channels_first(const ModelInput& input);

/// The model's B x 2N x 3 output `raw` (row 2i + s comes from input point i) placed on the configured base.
torch::Tensor place_on_base(const UpsamplerConfig& config, const ModelInput& input, const torch::Tensor& raw);

/// Zeroes a last layer when the base is interp (the untrained model is then the interp baseline).
void start_at_base(const UpsamplerConfig& config, torch::nn::Conv1d& last);

}  // namespace pcdist::upsampler
