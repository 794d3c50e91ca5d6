#include "pcdist/lidar/patch_partition.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/validation.hpp"

namespace pcdist::lidar {
namespace {

using Rows = std::vector<Eigen::Index>;

/// Splits rows[begin, end) into k parts of `size` rows each (the surplus left out at the leaves) and appends
/// each part, sorted, to `out`.
void bisect(const Cloud& points, Rows& rows, std::size_t begin, std::size_t end, Eigen::Index k, Eigen::Index size,
            std::vector<Rows>& out) {
  const auto m = static_cast<Eigen::Index>(end - begin);
  if (k == 1) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t r = begin; r < end; ++r) centroid += points.row(rows[r]).cast<double>().transpose();
    centroid /= static_cast<double>(m);
    std::vector<std::pair<double, Eigen::Index>> d;
    d.reserve(static_cast<std::size_t>(m));
    for (std::size_t r = begin; r < end; ++r)
      d.emplace_back((points.row(rows[r]).cast<double>().transpose() - centroid).squaredNorm(), rows[r]);
    std::partial_sort(d.begin(), d.begin() + size, d.end());
    Rows part(static_cast<std::size_t>(size));
    for (Eigen::Index j = 0; j < size; ++j) part[static_cast<std::size_t>(j)] = d[static_cast<std::size_t>(j)].second;
    std::sort(part.begin(), part.end());
    out.push_back(std::move(part));
    return;
  }
  Eigen::Vector3f lo = points.row(rows[begin]).transpose(), hi = lo;
  for (std::size_t r = begin; r < end; ++r) {
    lo = lo.cwiseMin(points.row(rows[r]).transpose());
    hi = hi.cwiseMax(points.row(rows[r]).transpose());
  }
  Eigen::Index axis = 0;
  (hi - lo).maxCoeff(&axis);
  const Eigen::Index k_low = k / 2, surplus = m - k * size;
  const auto m_low = static_cast<std::size_t>(k_low * size + surplus * k_low / k);
  std::nth_element(rows.begin() + static_cast<std::ptrdiff_t>(begin), rows.begin() + static_cast<std::ptrdiff_t>(begin + m_low),
                   rows.begin() + static_cast<std::ptrdiff_t>(end), [&](Eigen::Index a, Eigen::Index b) {
                     const float pa = points(a, axis), pb = points(b, axis);
                     return pa < pb || (pa == pb && a < b);
                   });
  bisect(points, rows, begin, begin + m_low, k_low, size, out);
  bisect(points, rows, begin + m_low, end, k - k_low, size, out);
}

}  // namespace

PatchPartition partition_patches(const Cloud& points, Eigen::Index patch_points, Eigen::Index tile_points) {
  constexpr const char* fn = "pcdist::lidar::partition_patches";
  metrics::require_valid_cloud(points, fn, "points");
  if (tile_points < 1) throw std::invalid_argument(fmt::format("{}: tile_points must be >= 1, got {}", fn, tile_points));
  if (patch_points < tile_points || patch_points % tile_points != 0)
    throw std::invalid_argument(fmt::format("{}: patch_points ({}) must be a multiple of tile_points ({})", fn, patch_points, tile_points));
  const Eigen::Index n = points.rows(), count = n / patch_points;
  if (count < 1)
    throw std::runtime_error(fmt::format("{}: a patch of {} points needs at least {} points, the cloud has {}", fn, patch_points,
                                         patch_points, n));
  PatchPartition p;
  Rows all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), Eigen::Index{0});
  bisect(points, all, 0, all.size(), count, patch_points, p.patches);
  p.patch_of.assign(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < p.patches.size(); ++k) {
    for (const auto r : p.patches[k]) p.patch_of[static_cast<std::size_t>(r)] = static_cast<int>(k);
    Rows rows = p.patches[k];
    p.tiles.emplace_back();
    bisect(points, rows, 0, rows.size(), patch_points / tile_points, tile_points, p.tiles.back());
  }
  return p;
}

std::vector<int> patch_of_nearest(const Cloud& points, const PatchPartition& partition, const Cloud& cloud) {
  constexpr const char* fn = "pcdist::lidar::patch_of_nearest";
  metrics::require_valid_cloud(points, fn, "points");
  metrics::require_valid_cloud(cloud, fn, "cloud");
  if (static_cast<Eigen::Index>(partition.patch_of.size()) != points.rows())
    throw std::invalid_argument(fmt::format("{}: the partition is of {} points, not of the {} given", fn, partition.patch_of.size(),
                                            points.rows()));
  std::vector<int> out(static_cast<std::size_t>(cloud.rows()), -1);
  const auto nn = metrics::nearest_neighbors(cloud, points, metrics::NeighborSearch::morton_blocks);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = partition.patch_of[static_cast<std::size_t>(nn.index[i])];
  return out;
}

}  // namespace pcdist::lidar
