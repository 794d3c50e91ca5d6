#pragma once
/// @file voxel_overlap.hpp
/// Occupancy agreement on a voxel grid (the voxel IoU of lidar upsampling papers, e.g. TULIP and ILN):
/// V(X) = { floor(p / s) : p in X } (integer cells of edge s, origin at the sensor frame's origin);
/// IoU = |V(P) n V(T)| / |V(P) u V(T)|, precision = |V(P) n V(T)| / |V(P)|, recall = |V(P) n V(T)| / |V(T)|,
/// F1 = 2 precision recall / (precision + recall).

#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::evaluate {

struct VoxelOverlap {
  double size_m = 0.0;
  long long prediction_voxels = 0, truth_voxels = 0, common_voxels = 0;
  double iou = 0.0, precision = 0.0, recall = 0.0, f1 = 0.0;
};

/// @param prediction, truth N by 3 and M by 3, metres; `*_select` mark the points that count (null: all)
/// @param size_m voxel edge (> 0)
/// @throws std::invalid_argument for size_m <= 0 or non-finite, a selection of the wrong size, or a side
///   without points; coordinates beyond 2^40 voxels from the origin.
/// @note O((N + M) log(N + M)) (sorted unique cells).
VoxelOverlap voxel_overlap(const Cloud& prediction, const Cloud& truth, double size_m,
                           const std::vector<char>* prediction_select = nullptr,
                           const std::vector<char>* truth_select = nullptr);

}  // namespace pcdist::evaluate
