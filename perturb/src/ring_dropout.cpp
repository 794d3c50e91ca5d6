#include "pcdist/perturb/ring_dropout.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "common.hpp"

namespace pcdist::perturb {

Cloud ring_dropout(const Cloud& cloud, const std::vector<int>& rings, const RingDropoutOptions& options,
                   ResampleReport* report) {
  constexpr const char* fn = "pcdist::perturb::ring_dropout";
  detail::require_cloud(cloud, fn);
  detail::require(rings.size() == static_cast<std::size_t>(cloud.rows()), fn,
                  "needs one ring id per point (#rings == #cloud)");
  detail::require(std::all_of(rings.begin(), rings.end(), [](int r) { return r >= 0; }), fn,
                  "ring ids must be >= 0");
  detail::require(std::isfinite(options.refill_relative_jitter) && options.refill_relative_jitter >= 0.0, fn,
                  "refill_relative_jitter must be finite and >= 0");
  Rng rng(options.seed);
  std::set<int> dropped;
  if (options.every != 0) {
    detail::require(options.every >= 2, fn, "every must be >= 2 (or 0 for the random fraction mode)");
    detail::require(options.phase >= 0 && options.phase < options.every, fn, "phase must be in [0, every)");
    for (const int r : rings)
      if (r % options.every == options.phase) dropped.insert(r);
  } else {
    detail::require(std::isfinite(options.fraction) && options.fraction >= 0.0 && options.fraction < 1.0, fn,
                    "fraction must be in [0, 1)");
    const std::set<int> present(rings.begin(), rings.end());
    const std::vector<int> ids(present.begin(), present.end());  // ascending: the choice is order-free
    const auto count = static_cast<Eigen::Index>(std::llround(options.fraction * double(ids.size())));
    for (const Eigen::Index k : detail::choose_without_replacement(static_cast<Eigen::Index>(ids.size()), count, rng))
      dropped.insert(ids[k]);
  }
  std::vector<std::uint8_t> removed(rings.size(), 0);
  std::size_t removed_count = 0;
  for (std::size_t i = 0; i < rings.size(); ++i) {
    removed[i] = dropped.count(rings[i]) ? 1 : 0;
    removed_count += removed[i];
  }
  detail::require(removed_count < rings.size(), fn, "the selection removes every point (no ring survives)");
  return detail::refill(cloud, removed, options.refill_relative_jitter, rng, report);
}

}  // namespace pcdist::perturb
