#include "pcdist/perturb/random.hpp"

#include <cmath>

namespace pcdist::perturb {

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64_mix(seed + SplitMix64::kGamma * (stream + 1));
}

std::uint64_t Rng::next() { return bits_.next(); }

double Rng::uniform() { return bits_.uniform(); }

std::uint64_t Rng::below(std::uint64_t count) {
  // rejection of the lowest 2^64 mod count values makes r % count exactly uniform
  const std::uint64_t threshold = (0 - count) % count;
  while (true) {
    const std::uint64_t r = next();
    if (r >= threshold) return r % count;
  }
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

Eigen::Vector3d Rng::unit_vector() {
  while (true) {
    const Eigen::Vector3d g(normal(), normal(), normal());
    const double norm = g.norm();
    if (norm > 1e-12) return g / norm;
  }
}

}  // namespace pcdist::perturb
