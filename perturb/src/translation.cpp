#include "pcdist/perturb/translation.hpp"

#include <cmath>

#include "common.hpp"

namespace pcdist::perturb {

Cloud translate(const Cloud& cloud, const TranslationOptions& options) {
  constexpr const char* fn = "pcdist::perturb::translate";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.distance) && options.distance >= 0.0, fn, "distance must be finite and >= 0");
  Eigen::Vector3d u;
  if (options.direction) {
    const double norm = options.direction->norm();
    detail::require(std::isfinite(norm) && norm > 0.0, fn, "direction must be finite and non-zero");
    u = *options.direction / norm;
  } else {
    Rng rng(options.seed);
    u = rng.unit_vector();
  }
  const Eigen::Vector3d shift = options.distance * u;
  Cloud out(cloud.rows(), 3);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i)
    for (int k = 0; k < 3; ++k) out(i, k) = static_cast<float>(double(cloud(i, k)) + shift[k]);
  return out;
}

}  // namespace pcdist::perturb
