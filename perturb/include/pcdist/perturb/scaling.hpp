#pragma once
/// @file scaling.hpp
/// Uniform scaling about the centroid.

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

struct ScalingOptions {
  double factor = 1.0;  ///< s > 0; 1 = identity
};

/// x' = c + s (x - c), c the centroid (mean of all three coordinates).
/// @param cloud  N by 3
/// @throws std::invalid_argument on an empty cloud, NaN/Inf, or factor <= 0 / non-finite
/// @note O(N), computed in double; deterministic.
Cloud scale(const Cloud& cloud, const ScalingOptions& options);

}  // namespace pcdist::perturb
