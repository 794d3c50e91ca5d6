#pragma once
// Portable seeded randomness for the simulator (splitmix64): the same seed gives the same scene and
// scan with any standard library, compiler or thread count.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace pcdist::lidar::detail {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class SimRng {
 public:
  explicit SimRng(std::uint64_t seed) : state_(splitmix64(seed ^ 0x5EED5EED5EEDull)) {}
  std::uint64_t next() { return splitmix64(state_ += 0x9E3779B97F4A7C15ull); }
  /// uniform in [0, 1)
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }  // [lo, hi]
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::uint64_t state_;
};

/// A stateless stream for one ray: SimRng(hash(seed, ring, column)).
inline SimRng ray_rng(std::uint64_t seed, int ring, int column) {
  return SimRng(splitmix64(seed * 0x100000001B3ull + static_cast<std::uint64_t>(ring) * 65537u +
                           static_cast<std::uint64_t>(column)));
}

}  // namespace pcdist::lidar::detail
