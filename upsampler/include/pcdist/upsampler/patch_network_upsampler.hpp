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

  /// The network run once on each tile, alone (no overlap, no merge): tiles[t] lists the rows of `scan` it
  /// sees, exactly n of them; a base-interp model gets their partners computed on the whole scan (as in
  /// training). Returns per tile its 2n by 3 output in metres (rows 2j, 2j + 1 from row j of the tile where the
  /// model ties them). @throws as upsample, and std::invalid_argument for a tile of another size than n or a
  /// row outside the scan.
  [[nodiscard]] std::vector<Cloud> upsample_tiles(const Cloud& scan, const std::vector<int>& ring,
                                                  const std::vector<std::vector<Eigen::Index>>& tiles) const;
  [[nodiscard]] const CheckpointMeta& meta() const { return meta_; }
  [[nodiscard]] PatchModel& network() const { return *net_; }

 private:
  /// The interp partners a base-interp model needs (empty otherwise), after the checks upsample documents.
  Cloud checked_partners(const Cloud& scan, const std::vector<int>& ring, const char* fn) const;
  /// The network on each patch of n rows, in batches of 8, each in its own normalised frame; outputs in metres.
  std::vector<Cloud> run_patches(const Cloud& scan, const Cloud& partner, const std::vector<std::vector<Eigen::Index>>& patches) const;
  PatchModelPtr net_;
  CheckpointMeta meta_;
  std::string name_;
};

}  // namespace pcdist::upsampler
