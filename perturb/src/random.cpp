#include "pcdist/perturb/random.hpp"

#include <cmath>

namespace pcdist::perturb {
namespace {

constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;

std::uint64_t splitmix_finalise(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix_finalise(seed + kGolden * (stream + 1));
}

std::uint64_t Rng::next() {
  state_ += kGolden;
  return splitmix_finalise(state_);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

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
