#include "pcdist/metrics/subsample.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::metrics {

std::vector<Eigen::Index> subsample_indices(Eigen::Index rows, Eigen::Index count, std::uint64_t seed) {
  if (count < 1 || count > rows)
    throw std::invalid_argument(fmt::format("subsample: count {} not in [1, {}]", count, rows));
  std::vector<Eigen::Index> index(static_cast<std::size_t>(rows));
  std::iota(index.begin(), index.end(), Eigen::Index{0});
  std::mt19937_64 rng(seed);
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto remaining = static_cast<std::uint64_t>(rows - i);
    const auto j = i + static_cast<Eigen::Index>(rng() % remaining);
    std::swap(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(j)]);
  }
  index.resize(static_cast<std::size_t>(count));
  std::sort(index.begin(), index.end());
  return index;
}

Cloud subsample(const Cloud& cloud, Eigen::Index count, std::uint64_t seed) {
  const auto index = subsample_indices(cloud.rows(), count, seed);
  Cloud out(count, 3);
  for (Eigen::Index i = 0; i < count; ++i) out.row(i) = cloud.row(index[static_cast<std::size_t>(i)]);
  return out;
}

}  // namespace pcdist::metrics
