#include "pcdist/perturb/dropout.hpp"

#include <cmath>

#include "common.hpp"

namespace pcdist::perturb {

Cloud dropout(const Cloud& cloud, const DropoutOptions& options, ResampleReport* report) {
  constexpr const char* fn = "pcdist::perturb::dropout";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.rate) && options.rate >= 0.0 && options.rate < 1.0, fn,
                  "rate must be in [0, 1)");
  detail::require(std::isfinite(options.refill_relative_jitter) && options.refill_relative_jitter >= 0.0, fn,
                  "refill_relative_jitter must be finite and >= 0");
  const Eigen::Index n = cloud.rows();
  const auto count = std::min<Eigen::Index>(n - 1, static_cast<Eigen::Index>(std::llround(options.rate * double(n))));
  Rng rng(options.seed);
  std::vector<std::uint8_t> removed(static_cast<std::size_t>(n), 0);
  for (const Eigen::Index i : detail::choose_without_replacement(n, count, rng)) removed[i] = 1;
  return detail::refill(cloud, removed, options.refill_relative_jitter, rng, report);
}

}  // namespace pcdist::perturb
