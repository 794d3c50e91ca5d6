#pragma once
/// @file ring_dropout.hpp
/// Removing whole scan lines (rings), refilled back to N points (resampling.hpp states the rule).
/// With every = 2 this is the paper's 2x decimation (drop every second ring).

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/perturb/resampling.hpp"

namespace pcdist::perturb {

struct RingDropoutOptions {
  /// Periodic mode (every >= 2): remove rings whose id r satisfies r mod every == phase.
  int every = 0;
  int phase = 0;  ///< in [0, every)
  /// Random mode (every == 0): remove round(fraction * R) of the R distinct ring ids present, chosen
  /// uniformly without replacement from the seed; fraction in [0, 1).
  double fraction = 0.0;
  double refill_relative_jitter = kDefaultRefillRelativeJitter;  ///< >= 0, see resampling.hpp
  std::uint64_t seed = 0;  ///< ring choice (random mode) and refill
};

/// Removes every point of the selected rings and refills their rows with jittered survivor copies.
/// @param cloud   N by 3
/// @param rings   N ring ids (any integers >= 0; e.g. the beam index of a lidar)
/// @param report  optional: which rows were removed, where each output row comes from
/// @return N by 3
/// @throws std::invalid_argument on an empty cloud, NaN/Inf, #rings != N, a negative ring id, bad
///   every/phase/fraction, or when the selection removes every point
/// @note O(N log N); deterministic from the seed.
Cloud ring_dropout(const Cloud& cloud, const std::vector<int>& rings, const RingDropoutOptions& options,
                   ResampleReport* report = nullptr);

}  // namespace pcdist::perturb
