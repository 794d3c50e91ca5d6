#pragma once
/// @file dropout.hpp
/// Random point dropout, refilled back to N points (resampling.hpp states the rule).

#include <cstdint>

#include "pcdist/cloud.hpp"
#include "pcdist/perturb/resampling.hpp"

namespace pcdist::perturb {

struct DropoutOptions {
  double rate = 0.1;  ///< fraction of points removed, in [0, 1); round(rate * N) points, at most N - 1
  double refill_relative_jitter = kDefaultRefillRelativeJitter;  ///< >= 0, see resampling.hpp
  std::uint64_t seed = 0;
};

/// Removes round(rate * N) points chosen uniformly without replacement (partial Fisher-Yates), then
/// refills their rows with jittered copies of uniformly chosen survivors.
/// @param cloud   N by 3
/// @param report  optional: which rows were removed, where each output row comes from
/// @return N by 3
/// @throws std::invalid_argument on an empty cloud, NaN/Inf, rate outside [0, 1) or negative jitter
/// @note O(N); deterministic from the seed.
Cloud dropout(const Cloud& cloud, const DropoutOptions& options, ResampleReport* report = nullptr);

}  // namespace pcdist::perturb
