#include "pcdist/upsampler/scan_upsampler.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::upsampler {

Cloud ScanUpsampler::upsample_pair(const std::vector<PatchPair>& /*pairs*/, std::size_t /*index*/) const {
  throw std::invalid_argument(fmt::format("ScanUpsampler::upsample_pair: {} upsamples whole scans only, not n-point patches",
                                          info().name));
}

}  // namespace pcdist::upsampler
