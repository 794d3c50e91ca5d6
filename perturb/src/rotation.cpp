#include "pcdist/perturb/rotation.hpp"

#include <cmath>
#include <numbers>

#include "common.hpp"

namespace pcdist::perturb {

Cloud rotate(const Cloud& cloud, const RotationOptions& options) {
  constexpr const char* fn = "pcdist::perturb::rotate";
  detail::require_cloud(cloud, fn);
  detail::require(std::isfinite(options.degrees), fn, "the angle must be finite");
  const double theta = options.degrees * std::numbers::pi / 180.0;
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  if (options.pivot == Pivot::centroid) {
    pivot = detail::centroid(cloud);
    pivot.z() = 0.0;
  }
  Cloud out(cloud.rows(), 3);
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    const double x = double(cloud(i, 0)) - pivot.x(), y = double(cloud(i, 1)) - pivot.y();
    out(i, 0) = static_cast<float>(pivot.x() + c * x - s * y);
    out(i, 1) = static_cast<float>(pivot.y() + s * x + c * y);
    out(i, 2) = cloud(i, 2);
  }
  return out;
}

}  // namespace pcdist::perturb
