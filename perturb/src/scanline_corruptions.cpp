#include "pcdist/perturb/scanline_corruptions.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "common.hpp"
#include "pcdist/lidar/ring_fit.hpp"

namespace pcdist::perturb {
namespace {

void require_scan(const Cloud& points, const std::vector<int>& ring, const char* fn) {
  detail::require_cloud(points, fn);
  detail::require(ring.size() == static_cast<std::size_t>(points.rows()), fn,
                  fmt::format("needs one ring id per point, got {} ids for {} points", ring.size(), points.rows()));
  detail::require(std::all_of(ring.begin(), ring.end(), [](int r) { return r >= 0; }), fn, "ring ids must be >= 0");
}

void require_fraction(double fraction, const char* fn) {
  detail::require(std::isfinite(fraction) && fraction >= 0.0, fn,
                  fmt::format("fraction must be finite and >= 0, got {}", fraction));
}

/// s_b per entry of scan.ids; needs two rings.
std::vector<double> spacing_of(const lidar::FittedRingIds& scan, const char* fn) {
  detail::require(scan.ids.size() >= 2, fn,
                  fmt::format("needs at least 2 distinct rings for a beam spacing, got {}", scan.ids.size()));
  std::vector<double> elevation;
  for (const auto& f : scan.fits) elevation.push_back(f.elevation_rad);
  return local_beam_spacing(elevation);
}

/// Row i of `points` rotated by delta in elevation about its beam origin (0, 0, origin_height).
Eigen::RowVector3f moved_in_elevation(const Cloud& points, Eigen::Index i, double origin_height, double delta) {
  const double x = points(i, 0), y = points(i, 1);
  const double r = std::hypot(x, y), dz = double(points(i, 2)) - origin_height;
  const double rho = std::hypot(r, dz);
  const double elevation = std::atan2(dz, r) + delta;
  const double r_new = rho * std::cos(elevation);
  const double z_new = origin_height + rho * std::sin(elevation);
  if (r == 0.0) return {static_cast<float>(r_new), 0.0f, static_cast<float>(z_new)};  // no azimuth: x >= 0 half-plane
  const double scale = r_new / r;
  return {static_cast<float>(x * scale), static_cast<float>(y * scale), static_cast<float>(z_new)};
}

/// Every row moved by delta_of(i) about its ring's origin; rows with delta 0 are copied.
template <class DeltaOfRow>
CorruptedScan moved_scan(const Cloud& points, const std::vector<int>& ring, const lidar::FittedRingIds& scan, DeltaOfRow delta_of) {
  CorruptedScan out{points, ring};
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double delta = delta_of(i);
    if (delta != 0.0) out.points.row(i) = moved_in_elevation(points, i, scan.fits[scan.index[i]].offset_m, delta);
  }
  return out;
}

}  // namespace

std::vector<double> local_beam_spacing(const std::vector<double>& elevation_rad) {
  constexpr const char* fn = "pcdist::perturb::local_beam_spacing";
  const std::size_t R = elevation_rad.size();
  detail::require(R >= 2, fn, fmt::format("needs at least 2 rings, got {}", R));
  detail::require(std::all_of(elevation_rad.begin(), elevation_rad.end(), [](double e) { return std::isfinite(e); }),
                  fn, "elevations must be finite");
  std::vector<std::size_t> order(R);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return elevation_rad[a] < elevation_rad[b]; });
  std::vector<double> spacing(R);
  for (std::size_t k = 0; k < R; ++k) {
    const double e = elevation_rad[order[k]];
    double sum = 0.0;
    int neighbours = 0;
    if (k > 0) { sum += std::abs(e - elevation_rad[order[k - 1]]); ++neighbours; }
    if (k + 1 < R) { sum += std::abs(elevation_rad[order[k + 1]] - e); ++neighbours; }
    spacing[order[k]] = sum / neighbours;
  }
  return spacing;
}

CorruptedScan elevation_jitter(const Cloud& points, const std::vector<int>& ring, double fraction, std::uint64_t seed) {
  constexpr const char* fn = "pcdist::perturb::elevation_jitter";
  require_scan(points, ring, fn);
  require_fraction(fraction, fn);
  const auto scan = lidar::fit_ring_ids(points, ring, lidar::RingNumbering::present_ids);
  const std::vector<double> spacing = spacing_of(scan, fn);
  Rng rng(seed);
  return moved_scan(points, ring, scan, [&](Eigen::Index i) { return fraction * spacing[scan.index[i]] * rng.normal(); });
}

CorruptedScan spread_between_lines(const Cloud& points, const std::vector<int>& ring, std::uint64_t seed) {
  constexpr const char* fn = "pcdist::perturb::spread_between_lines";
  require_scan(points, ring, fn);
  const auto scan = lidar::fit_ring_ids(points, ring, lidar::RingNumbering::present_ids);
  const std::vector<double> spacing = spacing_of(scan, fn);
  Rng rng(seed);
  return moved_scan(points, ring, scan, [&](Eigen::Index i) { return spacing[scan.index[i]] * (rng.uniform() - 0.5); });
}

int median_elevation_ring(const Cloud& points, const std::vector<int>& ring) {
  constexpr const char* fn = "pcdist::perturb::median_elevation_ring";
  require_scan(points, ring, fn);
  const auto scan = lidar::fit_ring_ids(points, ring, lidar::RingNumbering::present_ids);
  std::vector<std::size_t> order(scan.ids.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // ids ascending already, so a stable sort breaks elevation ties by id
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scan.fits[a].elevation_rad < scan.fits[b].elevation_rad; });
  return scan.ids[order[(order.size() - 1) / 2]];
}

CorruptedScan remove_ring(const Cloud& points, const std::vector<int>& ring, int which) {
  constexpr const char* fn = "pcdist::perturb::remove_ring";
  require_scan(points, ring, fn);
  std::vector<Eigen::Index> kept;
  for (std::size_t i = 0; i < ring.size(); ++i)
    if (ring[i] != which) kept.push_back(static_cast<Eigen::Index>(i));
  detail::require(kept.size() < ring.size(), fn, fmt::format("no point has ring id {}", which));
  detail::require(!kept.empty(), fn, fmt::format("ring {} is the only ring: nothing would be left", which));
  CorruptedScan out{Cloud(static_cast<Eigen::Index>(kept.size()), 3), {}};
  out.ring.reserve(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    out.points.row(static_cast<Eigen::Index>(k)) = points.row(kept[k]);
    out.ring.push_back(ring[kept[k]]);
  }
  return out;
}

CorruptedScan shift_rings(const Cloud& points, const std::vector<int>& ring, const std::function<bool(int)>& shifted,
                          double fraction) {
  constexpr const char* fn = "pcdist::perturb::shift_rings";
  require_scan(points, ring, fn);
  require_fraction(fraction, fn);
  detail::require(static_cast<bool>(shifted), fn, "needs a ring predicate (got an empty std::function)");
  const auto scan = lidar::fit_ring_ids(points, ring, lidar::RingNumbering::present_ids);
  const std::vector<double> spacing = spacing_of(scan, fn);
  std::vector<double> delta(scan.ids.size(), 0.0);
  for (std::size_t k = 0; k < scan.ids.size(); ++k)
    if (shifted(scan.ids[k])) delta[k] = -fraction * spacing[k];
  return moved_scan(points, ring, scan, [&](Eigen::Index i) { return delta[scan.index[i]]; });
}

CorruptedScan shift_rings(const Cloud& points, const std::vector<int>& ring, lidar::KeepRings kept, double fraction) {
  return shift_rings(points, ring, [kept](int id) { return !lidar::is_kept(id, kept); }, fraction);
}

}  // namespace pcdist::perturb
