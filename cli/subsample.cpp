#include "subsample.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "usage_error.hpp"

namespace pcdist::cli {

Cloud subsample(const Cloud& cloud, Eigen::Index count, std::uint64_t seed, const char* what) {
  if (count < 1 || count > cloud.rows()) {
    throw UsageError(fmt::format("--equalize {}: {} has {} points; choose N between 1 and the smaller cloud's size",
                                 count, what, cloud.rows()));
  }
  std::vector<Eigen::Index> index(cloud.rows());
  std::iota(index.begin(), index.end(), Eigen::Index{0});
  std::mt19937_64 rng(seed);
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto remaining = static_cast<std::uint64_t>(cloud.rows() - i);
    const auto j = i + static_cast<Eigen::Index>(rng() % remaining);
    std::swap(index[i], index[j]);
  }
  std::sort(index.begin(), index.begin() + count);
  Cloud out(count, 3);
  for (Eigen::Index i = 0; i < count; ++i) out.row(i) = cloud.row(index[i]);
  return out;
}

}  // namespace pcdist::cli
