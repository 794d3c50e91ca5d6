#pragma once
/// @file ring_refiner_net.hpp
/// The ring refiner's network, feature standardisation and checkpoint (ring_refiner.hpp), shared by its
/// inference (ring_refiner.cpp) and its training (ring_refiner_training.cpp). Internal to pcdist::upsampler.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "pcdist/upsampler/ring_refiner.hpp"

namespace pcdist::upsampler::refiner {

/// Linear(7, H) ReLU Linear(H, H) ReLU Linear(H, 3), the last layer zero-initialised (the untrained refiner is
/// exactly interp). forward: M x 7 standardised features -> M x 3 local-frame offsets (metres).
struct RefinerNetImpl : torch::nn::Module {
  explicit RefinerNetImpl(int hidden);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Linear l1, l2, l3;
};
TORCH_MODULE(RefinerNet);

/// The standardisation of the features (the training set's mean and standard deviation per column).
struct Standardiser {
  std::vector<float> mean, scale;
  /// (f - mean) / scale, an M x 7 float tensor (a copy).
  [[nodiscard]] torch::Tensor apply(const RefinerFeatures& f) const;
};

struct RefinerMeta {
  int hidden = 64;
  Standardiser standardiser;
  nlohmann::json provenance;  ///< revision, data, splits, seed, loss, options, epoch, best_epoch, ...
};

/// Writes the checkpoint (format kRingRefinerFormat) atomically.
void save_refiner(const std::filesystem::path& path, RefinerNet& net, const RefinerMeta& meta);

/// The network of an opened checkpoint, in eval mode; meta filled from its header.
/// @throws std::runtime_error naming the file for another format, a bad header or bad parameters.
RefinerNet load_refiner(CheckpointFile& file, RefinerMeta& meta);

/// The refined positions: n + o_0 (cos a, sin a, 0) + o_1 (-sin a, cos a, 0) + o_2 (0, 0, 1), a = atan2(y_n, x_n).
/// @param made M x 3 new points (interp), @param offsets M x 3 (radial, tangential, vertical); differentiable in offsets.
torch::Tensor place(const torch::Tensor& made, const torch::Tensor& offsets);

}  // namespace pcdist::upsampler::refiner
