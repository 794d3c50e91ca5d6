#pragma once
/// @file scan_upsampler.hpp
/// What every upsampler of the suite is: a whole low-resolution lidar scan in, the upsampled scan out.
/// Implemented by the patch networks (patch_network_upsampler.hpp: the reference network, PU-Net, 3PU,
/// PU-GAN), the ring refiner (ring_refiner.hpp) and the non-learned baselines (ring_baseline_upsampler.hpp:
/// duplicate, interp, midpoint). open_upsampler (open_upsampler.hpp) gives the one a model file holds.
/// Torch-free interface.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/upsampler/dataset.hpp"

namespace pcdist::upsampler {

struct UpsampleStats {
  int patches = 0;  ///< patches the scan was covered with (1 for a method that takes the scan whole)
  std::int64_t input_points = 0, output_points = 0;
  double seconds = 0.0;  ///< wall time of the upsampling
};

/// What an upsampler is, for reports (evaluate_model) and for drawing its evaluation patches.
struct UpsamplerInfo {
  std::string name;               ///< the model file, or "baseline: input duplicated", "baseline: interp", ...
  std::string loss = "none";      ///< the training loss (a metric name); "none" when not trained with a metric
  std::string config = "none";    ///< its configuration's name (config.hpp); "none" without one
  int epochs = 0;                 ///< epochs trained
  std::int64_t patch_points = 0;  ///< n of the patches it upsamples; 0: any n
  int val_patches_per_scan = 0;   ///< evaluation patches per held-out scan its configuration asks for; 0: none
  bool upsamples_pairs = false;   ///< upsample_pair is implemented: n points in, 2n out
};

class ScanUpsampler {
 public:
  virtual ~ScanUpsampler() = default;

  /// @param scan N by 3, metres, a low-resolution scan
  /// @param ring N ring ids (e.g. lidar::assign_rings); what needs none accepts an empty vector
  /// @param stats if not null, receives patch and point counts and the wall time
  /// @return M by 3, metres (2N for the patch networks and duplicate; N + new points for interp, midpoint
  ///   and the ring refiner, the input first)
  virtual Cloud upsample(const Cloud& scan, const std::vector<int>& ring, UpsampleStats* stats = nullptr) const = 0;

  [[nodiscard]] virtual UpsamplerInfo info() const = 0;

  /// The prediction for pairs[index] (dataset.hpp, the patches evaluate_model scores): 2n by 3 in the pair's
  /// normalised frame, from its normalised input (and partner and sensor) alone. Row order: rows 2j, 2j + 1
  /// come from input row j where the upsampler ties them (the reference network, 3PU, duplicate).
  /// The default throws std::invalid_argument naming info().name: the upsampler takes whole scans only.
  [[nodiscard]] virtual Cloud upsample_pair(const std::vector<PatchPair>& pairs, std::size_t index) const;
};

}  // namespace pcdist::upsampler
