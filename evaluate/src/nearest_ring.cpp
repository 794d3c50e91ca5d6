#include "pcdist/evaluate/nearest_ring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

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

std::vector<lidar::RingFit> fit_ring_ids(const Cloud& points, const std::vector<int>& ring) {
  if (ring.size() != static_cast<std::size_t>(points.rows()))
    throw std::invalid_argument(fmt::format("fit_ring_ids: {} ring ids for {} points", ring.size(), points.rows()));
  lidar::RingAssignment a;
  a.ring = ring;
  int top = -1;
  for (int r : ring) {
    if (r < 0) throw std::invalid_argument(fmt::format("fit_ring_ids: negative ring id {}", r));
    top = std::max(top, r);
  }
  a.rings = top + 1;
  a.points.assign(static_cast<std::size_t>(a.rings), 0);
  for (int r : ring) ++a.points[static_cast<std::size_t>(r)];
  return lidar::fit_rings(points, a);
}

}  // namespace pcdist::evaluate
