#pragma once
/// @file cloud.hpp
/// The point-cloud type shared by every pcdist library.

#include <Eigen/Core>

namespace pcdist {

/// A point cloud: N rows of (x, y, z), row-major, float — the memory layout of KITTI `.bin`
/// files and of contiguous (N, 3) torch tensors. Metrics accumulate in double.
using Cloud = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A gradient with respect to a cloud: same shape and layout as the cloud (N x 3).
using CloudGradient = Cloud;

/// Unit directions for sliced metrics: L rows of (x, y, z).
using Directions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

}  // namespace pcdist
