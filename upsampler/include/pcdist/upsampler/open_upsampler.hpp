#pragma once
/// @file open_upsampler.hpp
/// The one way to load a trained upsampler: the model file is opened once, its header says which kind it
/// is, and the matching ScanUpsampler is returned. Torch-free interface.

#include <memory>
#include <string>

#include "pcdist/upsampler/scan_upsampler.hpp"

namespace pcdist::upsampler {

/// A patch-model checkpoint (checkpoint.hpp) gives a PatchNetworkUpsampler (patch_network_upsampler.hpp), a
/// ring-refiner checkpoint (ring_refiner.hpp) the ring refiner.
/// @throws std::runtime_error "<path>: cannot open", "<path>: not a pcdist upsampler checkpoint (...)",
///   "<path>: bad checkpoint header: ..." (open_checkpoint, checkpoint_meta) or what loading the parameters throws.
std::unique_ptr<ScanUpsampler> open_upsampler(const std::string& path);

}  // namespace pcdist::upsampler
