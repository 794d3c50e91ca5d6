#pragma once
/// @file random.hpp
/// The seeded random bits of every pcdist library: SplitMix64 (Steele, Lea, Flood, "Fast splittable
/// pseudorandom number generators", OOPSLA 2014). Fully specified integer arithmetic, so the same seed
/// gives the same stream with any compiler, standard library or thread count (the standard
/// distributions are not fixed by the standard, so they are not used).

#include <cstdint>

namespace pcdist {

/// The SplitMix64 output function: a bijective mix of 64 bits,
///   z ^= z >> 30; z *= 0xBF58476D1CE4E5B9; z ^= z >> 27; z *= 0x94D049BB133111EB; z ^= z >> 31.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A 64-bit hash of one value: splitmix64_mix(x + gamma), the first output of SplitMix64{x}.
constexpr std::uint64_t splitmix64(std::uint64_t x);

/// The SplitMix64 generator: state s_{k+1} = s_k + gamma (gamma = 0x9E3779B97F4A7C15, the odd integer
/// nearest 2^64 / golden ratio), output k = splitmix64_mix(s_k) for k >= 1, s_0 the seed.
/// @note not thread safe: one generator per stream of draws.
class SplitMix64 {
 public:
  static constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;

  constexpr explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  /// The next 64 random bits.
  constexpr std::uint64_t next() { return splitmix64_mix(state_ += kGamma); }
  /// Uniform in [0, 1): the top 53 bits of next() times 2^-53.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in (0, 1]: (the top 53 bits of next() + 1) times 2^-53 (a valid argument of log).
  double uniform_positive() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }
  /// The state s_k (the seed of a generator that goes on with the same stream).
  [[nodiscard]] constexpr std::uint64_t state() const { return state_; }

 private:
  std::uint64_t state_;
};

constexpr std::uint64_t splitmix64(std::uint64_t x) { return SplitMix64{x}.next(); }

}  // namespace pcdist
