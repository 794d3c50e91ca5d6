#include "pcdist/perturb/range_noise.hpp"

#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace pcdist::perturb {

Cloud range_noise(const Cloud& cloud, const RangeNoiseOptions& options) {
  constexpr const char* fn = "pcdist::perturb::range_noise";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.sigma) && options.sigma >= 0.0, fn, "sigma must be finite and >= 0");
  detail::require(std::isfinite(options.clip_sigmas) && options.clip_sigmas >= 0.0, fn,
                  "clip_sigmas must be finite and >= 0 (0 = no clipping)");
  detail::require(options.origin.allFinite(), fn, "origin must be finite");
  if (options.sigma == 0.0) return cloud;
  Rng rng(options.seed);
  const double bound = options.clip_sigmas * options.sigma;
  Cloud out(cloud.rows(), 3);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    double e = options.sigma * rng.normal();  // drawn for every point, so row i's noise never depends on others
    if (bound > 0.0) e = std::clamp(e, -bound, bound);
    const Eigen::Vector3d ray = cloud.row(i).cast<double>().transpose() - options.origin;
    const double r = ray.norm();
    const Eigen::Vector3d moved = r > 0.0 ? Eigen::Vector3d(options.origin + ray * (1.0 + e / r)) : Eigen::Vector3d(options.origin + ray);
    out.row(i) = moved.cast<float>().transpose();
  }
  return out;
}

}  // namespace pcdist::perturb
