#include "pcdist/upsampler/patch_model.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/upsampler/fcae.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/pu3.hpp"
#include "pcdist/upsampler/pugan.hpp"
#include "pcdist/upsampler/punet.hpp"

namespace pcdist::upsampler {

PatchModelPtr make_model(const UpsamplerConfig& config) {
  check_config(config);
  if (config.model == "points") return std::make_shared<UpsamplerNetImpl>(config);
  if (config.model == "punet") return std::make_shared<PuNetImpl>(config);
  if (config.model == "3pu") return std::make_shared<Pu3Impl>(config);
  if (config.model == "pugan") return std::make_shared<PuGanImpl>(config);
  if (config.model == "fcae") return std::make_shared<PointNetFcaeImpl>(config);
  throw std::logic_error(fmt::format("make_model: model '{}' is in model_names() but has no network", config.model));
}

}  // namespace pcdist::upsampler
