#pragma once
/// @file random.hpp
/// The random numbers behind every perturbation: fixed algorithms, so the same seed gives the same
/// cloud on every platform, compiler and thread count (std::normal_distribution is not fixed by the
/// standard, so it is not used).

#include <cstdint>

#include <Eigen/Core>

#include "pcdist/random.hpp"

namespace pcdist::perturb {

/// SplitMix64 finaliser of seed + golden-ratio * (stream + 1): independent seeds for (seed, stream)
/// pairs, e.g. one per repeat of a sweep. Steele, Lea, Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

/// Distributions over SplitMix64 (pcdist/random.hpp) seeded with `seed`.
/// @note not thread safe; perturbations draw serially, so results never depend on the thread count.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : bits_(seed) {}
  /// next 64 random bits
  std::uint64_t next();
  /// uniform in [0, 1), 53 random bits
  double uniform();
  /// uniform integer in [0, count), count > 0 (modulo with rejection: exactly uniform)
  std::uint64_t below(std::uint64_t count);
  /// standard normal N(0, 1) by the Marsaglia polar method (pairs cached)
  double normal();
  /// uniform on the unit sphere S^2 (normalised Gaussian vector)
  Eigen::Vector3d unit_vector();

 private:
  SplitMix64 bits_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace pcdist::perturb
