#pragma once
/// @file patch_network_upsampler.hpp
/// A trained patch network (patch_model.hpp: points, punet, 3pu, pugan; fcae is loaded but refuses scans)
/// as a ScanUpsampler: the scan is tiled into patches of the model's n points, each run through the
/// network in its own normalised frame (upsample_scan, inference.hpp, spells out the tiling).

#include <string>
#include <vector>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/patch_model.hpp"
#include "pcdist/upsampler/scan_upsampler.hpp"

namespace pcdist::upsampler {

class PatchNetworkUpsampler final : public ScanUpsampler {
 public:
  /// @param net a network in eval mode, built with meta.config; @param name the model file (for messages)
  PatchNetworkUpsampler(PatchModelPtr net, CheckpointMeta meta, std::string name);

  /// 2N by 3 (PU-Net, PU-GAN: at most 2N). @throws std::invalid_argument for an autoencoder (fcae), a
  /// non-finite scan or, for base interp, ring.size() != N; std::runtime_error for N < n.
  Cloud upsample(const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats = nullptr) const override;

  /// name, loss, config name, epochs and n of the checkpoint; pairs for every model.
  [[nodiscard]] UpsamplerInfo info() const override;

  /// The network's output for pairs[index]: network_input (network.hpp) of that pair, 2n by 3 normalised.
  [[nodiscard]] Cloud upsample_pair(const std::vector<PatchPair>& pairs, std::size_t index) const override;

  [[nodiscard]] const CheckpointMeta& meta() const { return meta_; }
  [[nodiscard]] PatchModel& network() const { return *net_; }

 private:
  PatchModelPtr net_;
  CheckpointMeta meta_;
  std::string name_;
};

}  // namespace pcdist::upsampler
