#include "pcdist/evaluate/nearest_ring.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcdist::evaluate {

std::vector<int> nearest_rings(const Cloud& points, const std::vector<lidar::RingFit>& fits) {
  std::vector<int> usable;
  for (std::size_t b = 0; b < fits.size(); ++b)
    if (fits[b].points > 0) usable.push_back(static_cast<int>(b));
  if (usable.empty()) throw std::invalid_argument("nearest_rings: no ring has points");
  std::vector<int> out(static_cast<std::size_t>(points.rows()));
#pragma omp parallel for schedule(static) if (points.rows() > 20000)
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double x = points(i, 0), y = points(i, 1), z = points(i, 2);
    const double r = std::hypot(x, y);
    double best = std::numeric_limits<double>::infinity();
    int best_ring = usable.front();
    for (int b : usable) {
      const auto& f = fits[static_cast<std::size_t>(b)];
      const double residual = std::abs(std::atan2(z - f.offset_m, r) - f.elevation_rad);
      if (residual < best) best = residual, best_ring = b;
    }
    out[static_cast<std::size_t>(i)] = best_ring;
  }
  return out;
}

}  // namespace pcdist::evaluate
