#include "pcdist/evaluate/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::evaluate {
namespace {

double quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const auto above = std::min(below + 1, sorted.size() - 1);
  const double w = position - static_cast<double>(below);
  return sorted[below] * (1.0 - w) + sorted[above] * w;
}

}  // namespace

Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples, double level, std::uint64_t seed) {
  if (values.empty()) throw std::invalid_argument("bootstrap_mean_interval: no values");
  for (double v : values)
    if (!std::isfinite(v)) throw std::invalid_argument("bootstrap_mean_interval: a value is not finite");
  if (resamples < 1) throw std::invalid_argument(fmt::format("bootstrap_mean_interval: resamples must be >= 1, got {}", resamples));
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument(fmt::format("bootstrap_mean_interval: level must be in (0, 1), got {}", level));
  const std::size_t n = values.size();
  std::mt19937_64 rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (auto& m : means) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += values[static_cast<std::size_t>(rng() % n)];
    m = sum / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  return {quantile(means, (1.0 - level) / 2.0), quantile(means, (1.0 + level) / 2.0)};
}

}  // namespace pcdist::evaluate
