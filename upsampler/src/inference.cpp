#include "pcdist/upsampler/inference.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/open_upsampler.hpp"
#include "pcdist/upsampler/ring_refiner.hpp"
#include "pcdist/upsampler/runtime.hpp"

namespace pcdist::upsampler {

Cloud upsample_scan(const std::string& model, const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats,
                    int threads) {
  set_threads(threads);
  return open_upsampler(model)->upsample(scan, ring, stats);
}

void export_model(const std::string& checkpoint, const std::string& out) {
  auto file = open_checkpoint(checkpoint);
  if (file.format() == kRingRefinerFormat)
    throw std::runtime_error(fmt::format("{}: a ring refiner checkpoint has no optimiser state to drop", checkpoint));
  CheckpointMeta meta;
  const PatchModelPtr net = load_model(file, &meta);
  save_checkpoint(out, *net, nullptr, meta);
}

ForwardBenchmark benchmark_forward(const UpsamplerConfig& config, std::int64_t points, int repeats, int threads) {
  set_threads(threads);
  torch::manual_seed(0);
  const PatchModelPtr net = make_model(config);
  net->eval();
  torch::NoGradGuard no_grad;
  const auto x = torch::rand({1, config.model == "fcae" ? 2 * config.patch_points : points, input_channels(config)}) * 2 - 1;
  (void)net->forward(x);
  std::vector<double> t;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const auto a = std::chrono::steady_clock::now();
    (void)net->forward(x);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  ForwardBenchmark b;
  b.config = config.name;
  b.points = points;
  b.seconds = t[t.size() / 2];
  b.parameters = 0;  // what runs at inference: a GAN's discriminator does not
  for (const auto& p : net->generator_parameters()) b.parameters += p.numel();
  b.megabytes = static_cast<double>(b.parameters) * 4.0 / 1e6;
  b.threads = at::get_num_threads();
  return b;
}

}  // namespace pcdist::upsampler
