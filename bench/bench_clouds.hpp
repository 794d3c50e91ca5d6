#pragma once
// Deterministic benchmark inputs (the same generator as the tests, without GoogleTest).

#include <random>

#include "pcdist/cloud.hpp"

namespace pcdist::bench {

/// n points uniform in the unit cube from `seed`.
inline Cloud uniform_cloud(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = u(rng);
  return c;
}

}  // namespace pcdist::bench
