#include "pcdist/perturb/jitter.hpp"

#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace pcdist::perturb {

Cloud jitter(const Cloud& cloud, const JitterOptions& options) {
  constexpr const char* fn = "pcdist::perturb::jitter";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.sigma) && options.sigma >= 0.0, fn, "sigma must be finite and >= 0");
  detail::require(std::isfinite(options.clip_sigmas) && options.clip_sigmas >= 0.0, fn,
                  "clip_sigmas must be finite and >= 0 (0 = no clipping)");
  if (options.sigma == 0.0) return cloud;
  Rng rng(options.seed);
  const double bound = options.clip_sigmas * options.sigma;
  Cloud out(cloud.rows(), 3);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      double e = options.sigma * rng.normal();
      if (bound > 0.0) e = std::clamp(e, -bound, bound);
      out(i, k) = static_cast<float>(double(cloud(i, k)) + e);
    }
  }
  return out;
}

}  // namespace pcdist::perturb
