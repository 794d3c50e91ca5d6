#include "pcdist/lidar/patches.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "pcdist/metrics/validation.hpp"
#include "pcdist/random.hpp"

namespace pcdist::lidar {
namespace {

/// The n candidates nearest to `c` (ties: lower index), nearest first, and the largest distance.
std::vector<Eigen::Index> nearest(const Cloud& scan, const std::vector<Eigen::Index>& candidates, Eigen::Index c,
                                  Eigen::Index n, double& radius) {
  std::vector<std::pair<double, Eigen::Index>> d;
  d.reserve(candidates.size());
  for (const auto i : candidates) d.emplace_back((scan.row(i).cast<double>() - scan.row(c).cast<double>()).squaredNorm(), i);
  std::partial_sort(d.begin(), d.begin() + n, d.end());
  std::vector<Eigen::Index> out(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) out[static_cast<std::size_t>(k)] = d[static_cast<std::size_t>(k)].second;
  radius = std::sqrt(d[static_cast<std::size_t>(n - 1)].first);
  return out;
}

}  // namespace

Patch extract_patch(const Cloud& scan, const std::vector<int>& ring, const PatchOptions& options, int k) {
  constexpr const char* fn = "pcdist::lidar::extract_patch";
  metrics::require_valid_cloud(scan, fn, "scan");
  if (static_cast<Eigen::Index>(ring.size()) != scan.rows()) {
    throw std::invalid_argument(fmt::format("{}: {} ring ids for {} points", fn, ring.size(), scan.rows()));
  }
  if (options.points < 1) throw std::invalid_argument(fmt::format("{}: points must be >= 1, got {}", fn, options.points));
  if (k < 0) throw std::invalid_argument(fmt::format("{}: patch number must be >= 0, got {}", fn, k));
  std::vector<Eigen::Index> kept, dropped;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (ring[i] < 0) throw std::invalid_argument(fmt::format("{}: point {} has ring {}", fn, i, ring[i]));
    (is_kept(ring[i], options.keep) ? kept : dropped).push_back(static_cast<Eigen::Index>(i));
  }
  const Eigen::Index n = options.points;
  if (static_cast<Eigen::Index>(kept.size()) < n || static_cast<Eigen::Index>(dropped.size()) < n) {
    throw std::runtime_error(fmt::format("{}: a patch of {} points needs {} points on kept rings and {} on dropped rings, "
                                         "the scan has {} and {}", fn, n, n, n, kept.size(), dropped.size()));
  }
  Patch p;
  const std::uint64_t draw = splitmix64(splitmix64(options.seed) ^ static_cast<std::uint64_t>(k));
  p.centre_index = kept[static_cast<std::size_t>(draw % kept.size())];
  p.low_index = nearest(scan, kept, p.centre_index, n, p.low_radius);
  auto extra = nearest(scan, dropped, p.centre_index, n, p.dropped_radius);
  std::sort(p.low_index.begin(), p.low_index.end());
  std::sort(extra.begin(), extra.end());
  p.full_index = p.low_index;
  p.full_index.insert(p.full_index.end(), extra.begin(), extra.end());
  p.low.resize(n, 3);
  p.full.resize(2 * n, 3);
  for (Eigen::Index r = 0; r < n; ++r) p.low.row(r) = scan.row(p.low_index[static_cast<std::size_t>(r)]);
  for (Eigen::Index r = 0; r < 2 * n; ++r) p.full.row(r) = scan.row(p.full_index[static_cast<std::size_t>(r)]);
  p.centre = p.full.cast<double>().colwise().mean().transpose();
  double scale = 0.0;
  for (Eigen::Index r = 0; r < 2 * n; ++r) scale = std::max(scale, (p.full.row(r).cast<double>().transpose() - p.centre).norm());
  p.scale = scale > 0.0 ? scale : 1.0;  // all points identical: keep the cloud as it is
  return p;
}

std::vector<Patch> extract_patches(const Cloud& scan, const std::vector<int>& ring, const PatchOptions& options, int count) {
  if (count < 1) throw std::invalid_argument(fmt::format("pcdist::lidar::extract_patches: count must be >= 1, got {}", count));
  std::vector<Patch> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) out.push_back(extract_patch(scan, ring, options, k));
  return out;
}

Cloud normalized(const Cloud& cloud, const Patch& patch) {
  Cloud out(cloud.rows(), 3);
  for (Eigen::Index r = 0; r < cloud.rows(); ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = static_cast<float>((cloud(r, c) - patch.centre[c]) / patch.scale);
  return out;
}

}  // namespace pcdist::lidar
