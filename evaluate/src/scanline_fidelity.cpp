#include "pcdist/evaluate/scanline_fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/lidar/ring_fit.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"

namespace pcdist::evaluate {

BeamLines beam_lines_from_scan(const Cloud& scan, const std::vector<int>& ring, int min_points) {
  const auto fits = lidar::fit_ring_ids(scan, ring, lidar::RingNumbering::by_id).fits;
  std::vector<std::pair<double, double>> lines;
  for (const auto& f : fits)
    if (f.points >= min_points && std::isfinite(f.elevation_rad)) lines.emplace_back(f.elevation_rad, f.offset_m);
  if (lines.size() < 2) throw std::runtime_error("scan-line fidelity: fewer than 2 rings could be fitted");
  std::sort(lines.begin(), lines.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  BeamLines b;
  for (const auto& [e, h] : lines) b.elevation_rad.push_back(e), b.offset_m.push_back(h);
  return b;
}

FidelityResult scanline_fidelity(const Cloud& points, const BeamLines& beams) {
  const auto nb = beams.elevation_rad.size();
  if (nb < 2) throw std::invalid_argument("scanline_fidelity: needs at least 2 beams");
  if (points.rows() == 0) throw std::invalid_argument("scanline_fidelity: empty cloud");
  std::vector<double> spacing(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const double up = b > 0 ? beams.elevation_rad[b - 1] : beams.elevation_rad[b];
    const double down = b + 1 < nb ? beams.elevation_rad[b + 1] : beams.elevation_rad[b];
    spacing[b] = (up - down) / ((b > 0 && b + 1 < nb) ? 2.0 : 1.0);
    spacing[b] = std::max(spacing[b], 1e-6);
  }
  double sum = 0;
  Eigen::Index off = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const double r = std::hypot(static_cast<double>(points(i, 0)), static_cast<double>(points(i, 1)));
    const double z = points(i, 2);
    double best = std::numeric_limits<double>::infinity();
    std::size_t arg = 0;
    for (std::size_t b = 0; b < nb; ++b) {
      const double a = std::abs(std::atan2(z - beams.offset_m[b], r) - beams.elevation_rad[b]);
      if (a < best) best = a, arg = b;
    }
    const double s = std::min(1.0, best / spacing[arg]);
    sum += s;
    off += s > 0.25;
  }
  return {sum / static_cast<double>(points.rows()), static_cast<double>(off) / static_cast<double>(points.rows())};
}

double coverage(const Cloud& output, const Cloud& target) {
  if (output.rows() == 0 || target.rows() < 2) throw std::invalid_argument("coverage: needs an output and >= 2 target points");
  // the target's own spacing: nearest other target point (brute force over the patch; patches are small)
  std::vector<double> own(static_cast<std::size_t>(target.rows()));
  for (Eigen::Index i = 0; i < target.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < target.rows(); ++j)
      if (j != i) best = std::min(best, static_cast<double>((target.row(i) - target.row(j)).squaredNorm()));
    own[static_cast<std::size_t>(i)] = best;
  }
  std::vector<double> sorted = own;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double tau2 = sorted[sorted.size() / 2];
  const auto nn = metrics::nearest_neighbors(target, output);
  std::size_t covered = 0;
  for (double d2 : nn.squared_distance) covered += d2 <= tau2;
  return static_cast<double>(covered) / static_cast<double>(target.rows());
}

}  // namespace pcdist::evaluate
