#pragma once
/// @file bootstrap.hpp
/// Percentile bootstrap confidence interval of a mean over scans (Efron & Tibshirani, "An Introduction to
/// the Bootstrap", 1993, ch. 13): resample the n values with replacement B times, take the mean of each
/// resample, report the (1 - level)/2 and (1 + level)/2 quantiles of those B means.

#include <cstdint>
#include <vector>

namespace pcdist::evaluate {

struct Interval {
  double low = 0.0, high = 0.0;
};

/// @param values n >= 1 finite values (one per scan); n = 1 gives [v, v]
/// @param resamples B >= 1; @param level in (0, 1), e.g. 0.95; @param seed std::mt19937_64 seed
/// @return the percentile interval; quantiles by linear interpolation between order statistics
/// @throws std::invalid_argument for empty or non-finite values, B < 1 or level outside (0, 1).
/// @note O(B n). Deterministic in (values, B, level, seed).
Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples = 2000, double level = 0.95,
                                 std::uint64_t seed = 0);

}  // namespace pcdist::evaluate
