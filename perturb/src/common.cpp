#include "common.hpp"

#include <numeric>
#include <stdexcept>
#include <string>

#include "pcdist/metrics/validation.hpp"

namespace pcdist::perturb::detail {

void require(bool condition, std::string_view function, std::string_view what) {
  if (!condition) throw std::invalid_argument(std::string(function) + ": " + std::string(what));
}

void require_cloud(const Cloud& cloud, std::string_view function) {
  metrics::require_valid_cloud(cloud, function, "cloud");
}

Eigen::Vector3d centroid(const Cloud& cloud) {
  return cloud.cast<double>().colwise().mean().transpose();
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const Cloud& cloud) {
  return {cloud.colwise().minCoeff().cast<double>().transpose(), cloud.colwise().maxCoeff().cast<double>().transpose()};
}

std::vector<Eigen::Index> choose_without_replacement(Eigen::Index size, Eigen::Index count, Rng& rng) {
  std::vector<Eigen::Index> index(static_cast<std::size_t>(size));
  std::iota(index.begin(), index.end(), Eigen::Index{0});
  for (Eigen::Index i = 0; i < count; ++i) {
    const auto j = i + static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(size - i)));
    std::swap(index[i], index[j]);
  }
  index.resize(static_cast<std::size_t>(count));
  return index;
}

Cloud refill(const Cloud& cloud, const std::vector<std::uint8_t>& removed, double relative_jitter, Rng& rng,
             ResampleReport* report) {
  std::vector<std::int32_t> survivors;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i)
    if (!removed[i]) survivors.push_back(static_cast<std::int32_t>(i));
  const auto [lo, hi] = bounding_box(cloud);
  const double sigma = relative_jitter * (hi - lo).norm();
  Cloud out = cloud;
  std::vector<std::int32_t> source(cloud.rows());
  std::int64_t removed_count = 0;
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    source[i] = static_cast<std::int32_t>(i);
    if (!removed[i]) continue;
    ++removed_count;
    const std::int32_t s = survivors[rng.below(survivors.size())];
    source[i] = s;
    for (int k = 0; k < 3; ++k) out(i, k) = static_cast<float>(double(cloud(s, k)) + sigma * rng.normal());
  }
  if (report) *report = {removed, std::move(source), removed_count};
  return out;
}

}  // namespace pcdist::perturb::detail
