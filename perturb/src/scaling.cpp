#include "pcdist/perturb/scaling.hpp"

#include <cmath>

#include "common.hpp"

namespace pcdist::perturb {

Cloud scale(const Cloud& cloud, const ScalingOptions& options) {
  constexpr const char* fn = "pcdist::perturb::scale";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.factor) && options.factor > 0.0, fn, "factor must be finite and > 0");
  const Eigen::Vector3d c = detail::centroid(cloud);
  Cloud out(cloud.rows(), 3);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i)
    for (int k = 0; k < 3; ++k) out(i, k) = static_cast<float>(c[k] + options.factor * (double(cloud(i, k)) - c[k]));
  return out;
}

}  // namespace pcdist::perturb
