#include "pcdist/upsampler/inference.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/lidar/patch_partition.hpp"
#include "pcdist/upsampler/checkpoint.hpp"
#include "pcdist/upsampler/network.hpp"
#include "pcdist/upsampler/open_upsampler.hpp"
#include "pcdist/upsampler/patch_network_upsampler.hpp"
#include "pcdist/upsampler/ring_refiner.hpp"
#include "pcdist/upsampler/runtime.hpp"

namespace pcdist::upsampler {

Cloud upsample_scan(const std::string& model, const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats,
                    int threads) {
  set_threads(threads);
  return open_upsampler(model)->upsample(scan, ring, stats);
}

std::vector<Cloud> upsample_native_patches(const ScanUpsampler& upsampler, const Cloud& scan, const std::vector<int>& ring,
                                           std::int64_t patch_points) {
  constexpr const char* fn = "pcdist::upsampler::upsample_native_patches";
  const auto* net = dynamic_cast<const PatchNetworkUpsampler*>(&upsampler);
  if (net == nullptr || net->meta().config.model == "fcae")
    throw std::invalid_argument(fmt::format("{}: {} is not a patch network (it upsamples whole scans, or none): cut its whole-scan "
                                            "output along the partition instead (`pcdist partition`)", fn, upsampler.info().name));
  const std::int64_t n = net->meta().config.patch_points;
  if (patch_points < n || patch_points % n != 0)
    throw std::invalid_argument(fmt::format("{}: patches of {} points cannot be cut into the model's tiles of {}", fn, patch_points, n));
  const lidar::PatchPartition partition = lidar::partition_patches(scan, patch_points, n);
  std::vector<std::vector<Eigen::Index>> tiles;  // every patch's tiles in one call: the partners are computed once
  for (const auto& patch_tiles : partition.tiles) tiles.insert(tiles.end(), patch_tiles.begin(), patch_tiles.end());
  const std::vector<Cloud> parts = net->upsample_tiles(scan, ring, tiles);
  std::vector<Cloud> out;
  std::size_t t = 0;
  for (const auto& patch_tiles : partition.tiles) {
    Eigen::Index rows = 0;
    for (std::size_t j = 0; j < patch_tiles.size(); ++j) rows += parts[t + j].rows();
    Cloud stacked(rows, 3);
    Eigen::Index r = 0;
    for (std::size_t j = 0; j < patch_tiles.size(); ++j, ++t) stacked.middleRows(r, parts[t].rows()) = parts[t], r += parts[t].rows();
    out.push_back(std::move(stacked));
  }
  return out;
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
