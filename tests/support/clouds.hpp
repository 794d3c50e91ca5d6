#pragma once
/// @file clouds.hpp
/// Deterministic test clouds and a central finite-difference helper shared by the tests.

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>

#include "pcdist/cloud.hpp"

namespace pcdist::testing {

/// n points uniform in [0, 1)^3 (scaled by `scale`), from `seed`.
inline Cloud uniform_cloud(Eigen::Index n, std::uint64_t seed, float scale = 1.0f) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Cloud c(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c(i, k) = scale * u(rng);
  return c;
}

/// n points in `clusters` Gaussian blobs (std 0.05) with centres uniform in the unit cube.
inline Cloud clustered_cloud(Eigen::Index n, std::uint64_t seed, int clusters = 4) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> g(0.0f, 0.05f);
  Cloud centres(clusters, 3);
  for (int c = 0; c < clusters; ++c)
    for (int k = 0; k < 3; ++k) centres(c, k) = u(rng);
  Cloud cloud(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto c = static_cast<Eigen::Index>(i % clusters);
    for (int k = 0; k < 3; ++k) cloud(i, k) = centres(c, k) + g(rng);
  }
  return cloud;
}

/// A lidar-like patch: points on `rings` horizontal scan lines over a tilted ground plane,
/// 2 cm range noise — the structure (dense along lines, gaps between) that sliced metrics see.
inline Cloud scanline_cloud(Eigen::Index n, std::uint64_t seed, int rings = 16) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::normal_distribution<float> g(0.0f, 0.02f);
  Cloud cloud(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const float ring = static_cast<float>(i % rings);
    const float x = 5.0f + 0.4f * ring + g(rng);
    const float y = 2.0f * u(rng);
    cloud(i, 0) = x;
    cloud(i, 1) = y;
    cloud(i, 2) = -1.73f + 0.02f * x + g(rng);
  }
  return cloud;
}

/// Adds N(0, sigma^2) to every coordinate.
inline Cloud jittered(const Cloud& cloud, float sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g(0.0f, sigma);
  Cloud out = cloud;
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    for (int k = 0; k < 3; ++k) out(i, k) += g(rng);
  return out;
}

/// Central finite differences of f at x: (f(x + h e) - f(x - h e)) / 2h for every coordinate.
/// f takes the cloud (float) and returns a double value.
inline Eigen::MatrixXd finite_difference_gradient(const std::function<double(const Cloud&)>& f,
                                                  const Cloud& x, float h) {
  Eigen::MatrixXd grad(x.rows(), 3);
  Cloud probe = x;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float original = probe(i, k);
      probe(i, k) = original + h;
      const double up = f(probe);
      const float step_up = probe(i, k) - original;  // the step actually representable in float
      probe(i, k) = original - h;
      const double down = f(probe);
      const float step_down = original - probe(i, k);
      probe(i, k) = original;
      grad(i, k) = (up - down) / (static_cast<double>(step_up) + static_cast<double>(step_down));
    }
  }
  return grad;
}

}  // namespace pcdist::testing
