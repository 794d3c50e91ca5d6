#include "pcdist/metrics/directions.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::metrics {
namespace {

/// Row `l` of `directions` := the next direction of `rng`: four Box-Muller normals, the first
/// three normalised; a zero vector (probability ~0) is redrawn.
void next_direction(SplitMix64& rng, Directions& directions, Eigen::Index l) {
  double norm = 0.0;
  do {
    double g[4];
    for (int k = 0; k < 4; k += 2) {
      const double r = std::sqrt(-2.0 * std::log(rng.uniform_positive()));
      const double a = 2.0 * std::numbers::pi * rng.uniform_positive();
      g[k] = r * std::cos(a);
      g[k + 1] = r * std::sin(a);
    }
    for (int k = 0; k < 3; ++k) directions(l, k) = g[k];
    norm = directions.row(l).norm();
  } while (norm == 0.0);
  directions.row(l) /= norm;
}

}  // namespace

void DirectionStream::next(Directions& out, int count) {
  if (count < 0) {
    throw std::invalid_argument(fmt::format("pcdist::metrics::DirectionStream::next: count must be >= 0, got {}", count));
  }
  out.resize(count, 3);
  for (int l = 0; l < count; ++l) next_direction(rng_, out, l);
}

Directions random_directions(int count, std::uint64_t seed) {
  if (count <= 0) {
    throw std::invalid_argument(fmt::format("pcdist::metrics::random_directions: count must be > 0, got {}", count));
  }
  Directions directions;
  DirectionStream(seed).next(directions, count);
  return directions;
}

}  // namespace pcdist::metrics
