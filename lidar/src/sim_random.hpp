#pragma once
// Portable seeded randomness for the simulator (SplitMix64, pcdist/random.hpp): the same seed gives
// the same scene and scan with any standard library, compiler or thread count.

#include <cmath>
#include <cstdint>
#include <numbers>

#include "pcdist/random.hpp"

namespace pcdist::lidar::detail {

/// Draws of the simulator from SplitMix64 seeded with splitmix64(seed ^ 0x5EED5EED5EED) + gamma.
class SimRng {
 public:
  explicit SimRng(std::uint64_t seed) : bits_(splitmix64(seed ^ 0x5EED5EED5EEDull) + SplitMix64::kGamma) {}
  std::uint64_t next() { return bits_.next(); }
  /// uniform in [0, 1)
  double uniform() { return bits_.uniform(); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }  // [lo, hi]
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  SplitMix64 bits_;
};

/// A stateless stream for one ray: SimRng(hash(seed, ring, column)).
inline SimRng ray_rng(std::uint64_t seed, int ring, int column) {
  return SimRng(splitmix64(seed * 0x100000001B3ull + static_cast<std::uint64_t>(ring) * 65537u +
                           static_cast<std::uint64_t>(column)));
}

}  // namespace pcdist::lidar::detail
