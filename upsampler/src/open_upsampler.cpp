#include "pcdist/upsampler/open_upsampler.hpp"

#include <utility>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/patch_network_upsampler.hpp"
#include "pcdist/upsampler/ring_refiner.hpp"

namespace pcdist::upsampler {

std::unique_ptr<ScanUpsampler> open_upsampler(const std::string& path) {
  auto file = open_checkpoint(path);
  if (file.format() == kRingRefinerFormat) return load_ring_refiner(file);
  CheckpointMeta meta;
  auto net = load_model(file, &meta);  // any other format: checkpoint_meta's "bad checkpoint header"
  return std::make_unique<PatchNetworkUpsampler>(std::move(net), std::move(meta), path);
}

}  // namespace pcdist::upsampler
