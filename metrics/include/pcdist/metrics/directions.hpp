#pragma once
/// @file directions.hpp
/// Random projection directions for the sliced metrics, all at once or streamed in chunks.

#include <cstdint>

#include "pcdist/cloud.hpp"
#include "pcdist/random.hpp"

namespace pcdist::metrics {

/// `count` directions uniform on the unit sphere S^2: normalised standard Gaussian vectors
/// from SplitMix64 (pcdist/random.hpp) seeded with `seed`. Same seed, same directions (for one build;
/// compilers may contract the Box-Muller arithmetic differently under other flags). count by 3, 24
/// bytes each.
/// @throws std::invalid_argument if count <= 0
Directions random_directions(int count, std::uint64_t seed);

/// The sequence of random_directions(·, seed), produced a chunk at a time so memory does not grow
/// with the number of directions: after next(out, k1), next(out, k2), ... the chunks concatenated are
/// exactly random_directions(k1 + k2 + ..., seed) (same generator state carried across chunks).
class DirectionStream {
 public:
  explicit DirectionStream(std::uint64_t seed) : rng_(seed) {}
  /// Resizes `out` to count by 3 and fills it with the next `count` directions.
  /// @throws std::invalid_argument if count < 0
  void next(Directions& out, int count);

 private:
  SplitMix64 rng_;  ///< carried across chunks
};

}  // namespace pcdist::metrics
