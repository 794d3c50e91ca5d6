#pragma once
/// @file directions.hpp
/// Random projection directions for the sliced metrics.

#include <cstdint>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics {

/// `count` directions uniform on the unit sphere S^2: normalised standard Gaussian vectors
/// from a SplitMix64-seeded generator. Same seed, same directions, on every platform.
/// @throws std::invalid_argument if count <= 0
Directions random_directions(int count, std::uint64_t seed);

}  // namespace pcdist::metrics
