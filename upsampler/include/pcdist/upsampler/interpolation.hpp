#pragma once
/// @file interpolation.hpp
/// PointNet++ feature propagation: features known at M points are brought to N points by
/// inverse-distance weighting of the 3 nearest known points.

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "pcdist/cloud.hpp"

namespace pcdist::upsampler {

/// The 3 nearest reference points of every query point and their normalised inverse-distance weights
/// w_j = (1 / (d_j + 1e-8)) / sum_l (1 / (d_l + 1e-8)), d Euclidean. Fewer than 3 references: the
/// missing neighbours repeat the last one with weight 0.
struct ThreeNearest {
  std::vector<std::int64_t> index;  ///< N x 3, row-major
  std::vector<float> weight;        ///< N x 3, rows sum to 1
};

/// Brute-force 3-NN (ties: lowest index).
/// @param query N by 3 (raw rows), @param reference M by 3 (raw rows), M >= 1
/// @note O(N M). Qi et al., "PointNet++", NeurIPS 2017, section 3.4.
ThreeNearest three_nearest(const float* query, std::int64_t n, const float* reference, std::int64_t m);

/// Interpolates features.
/// @param features B x C x M
/// @param query_xyz B x N x 3, @param reference_xyz B x M x 3 (no gradient flows through coordinates)
/// @return B x C x N: sum_j w_ij features[:, :, idx_ij]
torch::Tensor interpolate_features(const torch::Tensor& features, const torch::Tensor& query_xyz,
                                   const torch::Tensor& reference_xyz);

}  // namespace pcdist::upsampler
