#include "pcdist/perturb/outliers.hpp"

#include <cmath>

#include "common.hpp"

namespace pcdist::perturb {

Cloud inject_outliers(const Cloud& cloud, const OutlierOptions& options, std::vector<std::uint8_t>* replaced) {
  constexpr const char* fn = "pcdist::perturb::inject_outliers";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.fraction) && options.fraction >= 0.0 && options.fraction <= 1.0, fn,
                  "fraction must be in [0, 1]");
  const Eigen::Index n = cloud.rows();
  const auto count = static_cast<Eigen::Index>(std::llround(options.fraction * double(n)));
  const auto [lo, hi] = detail::bounding_box(cloud);
  Rng rng(options.seed);
  Cloud out = cloud;
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(n), 0);
  for (const Eigen::Index i : detail::choose_without_replacement(n, count, rng)) {
    flags[i] = 1;
    for (int k = 0; k < 3; ++k) out(i, k) = static_cast<float>(lo[k] + (hi[k] - lo[k]) * rng.uniform());
  }
  if (replaced) *replaced = std::move(flags);
  return out;
}

}  // namespace pcdist::perturb
