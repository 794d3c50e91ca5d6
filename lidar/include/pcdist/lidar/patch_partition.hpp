#pragma once
/// @file patch_partition.hpp
/// Non-overlapping patches of a low-resolution scan, for scoring upsamplers patch by patch (the paper's
/// protocol: 4096 input points, 8192 ground-truth points per patch) without tiling or merge artefacts.
///
/// Method: recursive bisection (a balanced kd split). A set of m points that is to give k patches of
/// P points is cut at a coordinate of its widest axis (of the bounding box): the lower part keeps
/// floor(k / 2) P points plus its share of the m - k P surplus (floor(surplus floor(k/2) / k)), the upper
/// part the rest; a set with k = 1 keeps its P points nearest to its centroid and leaves its surplus
/// out (in no patch). So the scan gives floor(N / P) compact, box-like patches of exactly P points, the
/// left-out points spread over their borders. Each patch is split the same way, with no surplus, into
/// P / T tiles of T points: the inputs a patch network sees one at a time (its training patch size).
/// Ties (equal coordinates or distances) are broken by the lower index, so the partition depends on the
/// points and their order only.
///
/// A second cloud (the ground truth, or an upsampled scan) is cut along the same partition by
/// patch_of_nearest: each of its points goes to the patch of its nearest low-resolution point.

#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"

namespace pcdist::lidar {

struct PatchPartition {
  std::vector<std::vector<Eigen::Index>> patches;             ///< per patch, its rows (ascending), exactly P each
  std::vector<std::vector<std::vector<Eigen::Index>>> tiles;  ///< per patch, P / T tiles of T rows (ascending)
  std::vector<int> patch_of;                                  ///< per row: its patch, or -1 (left out)
};

/// The partition of `points` (N by 3, finite) into floor(N / patch_points) patches, each cut into
/// patch_points / tile_points tiles.
/// @throws std::invalid_argument naming pcdist::lidar::partition_patches for an empty or non-finite cloud,
///   tile_points < 1, or patch_points not a multiple of tile_points; std::runtime_error when N < patch_points.
/// @note O(N log^2 N). Thread safe.
PatchPartition partition_patches(const Cloud& points, Eigen::Index patch_points, Eigen::Index tile_points);

/// For every row of `cloud` (M by 3): the patch of its nearest row of `points` (ties: the lower row), or -1
/// when that row is in no patch. `points` and `partition` as partition_patches took and gave them.
/// @throws std::invalid_argument naming pcdist::lidar::patch_of_nearest for an empty or non-finite cloud or points, or a partition of another size than `points`.
std::vector<int> patch_of_nearest(const Cloud& points, const PatchPartition& partition, const Cloud& cloud);

}  // namespace pcdist::lidar
