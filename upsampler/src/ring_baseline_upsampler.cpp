#include "pcdist/upsampler/ring_baseline_upsampler.hpp"

#include <chrono>
#include <string>

namespace pcdist::upsampler {

RingBaselineUpsampler::RingBaselineUpsampler(const lidar::RingUpsampleOptions& options) : options_(options) {}

lidar::RingUpsampling RingBaselineUpsampler::upsample_rings(const Cloud& scan, const std::vector<int>& ring) const {
  return lidar::upsample_rings(scan, ring, options_);
}

Cloud RingBaselineUpsampler::upsample(const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats) const {
  const auto t0 = std::chrono::steady_clock::now();
  Cloud out = upsample_rings(scan, ring).points;
  if (stats) {
    stats->patches = 1;
    stats->input_points = scan.rows();
    stats->output_points = out.rows();
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return out;
}

UpsamplerInfo RingBaselineUpsampler::info() const {
  UpsamplerInfo i;
  const bool duplicate = options_.method == lidar::UpsampleMethod::duplicate;
  i.name = duplicate ? std::string("baseline: input duplicated") : "baseline: " + std::string(lidar::to_string(options_.method));
  i.upsamples_pairs = duplicate;
  return i;
}

Cloud RingBaselineUpsampler::upsample_pair(const std::vector<PatchPair>& pairs, std::size_t index) const {
  if (options_.method != lidar::UpsampleMethod::duplicate) return ScanUpsampler::upsample_pair(pairs, index);
  const Cloud& input = pairs.at(index).input;
  Cloud pred(2 * input.rows(), 3);
  for (Eigen::Index r = 0; r < input.rows(); ++r) pred.row(2 * r) = pred.row(2 * r + 1) = input.row(r);
  return pred;
}

}  // namespace pcdist::upsampler
