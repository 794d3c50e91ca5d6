#include "pcdist/lidar/ring_fit.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::lidar {

FittedRingIds fit_ring_ids(const Cloud& points, const std::vector<int>& ring, RingNumbering numbering) {
  constexpr const char* fn = "pcdist::lidar::fit_ring_ids";
  if (ring.size() != static_cast<std::size_t>(points.rows()))
    throw std::invalid_argument(fmt::format("{}: {} ring ids for {} points", fn, ring.size(), points.rows()));
  for (const int r : ring)
    if (r < 0) throw std::invalid_argument(fmt::format("{}: negative ring id {}", fn, r));

  FittedRingIds out;
  if (numbering == RingNumbering::by_id) {
    const int top = ring.empty() ? -1 : *std::max_element(ring.begin(), ring.end());
    out.ids.resize(static_cast<std::size_t>(top + 1));
    for (int id = 0; id <= top; ++id) out.ids[static_cast<std::size_t>(id)] = id;
    out.index = ring;
  } else {
    out.ids = ring;
    std::sort(out.ids.begin(), out.ids.end());
    out.ids.erase(std::unique(out.ids.begin(), out.ids.end()), out.ids.end());
    out.index.reserve(ring.size());
    for (const int id : ring)
      out.index.push_back(static_cast<int>(std::lower_bound(out.ids.begin(), out.ids.end(), id) - out.ids.begin()));
  }
  RingAssignment assignment;
  assignment.ring = out.index;
  assignment.rings = static_cast<int>(out.ids.size());
  assignment.points.assign(out.ids.size(), 0);
  for (const int k : out.index) ++assignment.points[static_cast<std::size_t>(k)];
  out.fits = fit_rings(points, assignment);
  return out;
}

}  // namespace pcdist::lidar
