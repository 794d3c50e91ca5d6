#pragma once
/// @file grouping.hpp
/// Batched point grouping of the PointNet++-style baselines: farthest point sampling of a batch, gathering
/// rows or feature columns by index, and ball query. Indices never carry gradient; gathered values do.

#include <cstdint>

#include <torch/torch.h>

namespace pcdist::upsampler {

/// Farthest point sampling (fps.hpp, start 0) of every patch: @param xyz B x N x 3 @return B x M (long).
torch::Tensor sample_farthest(const torch::Tensor& xyz, std::int64_t m);

/// out[b, i] = rows[b, index[b, i]]: @param rows B x N x C, @param index B x M (long) @return B x M x C.
torch::Tensor gather_rows(const torch::Tensor& rows, const torch::Tensor& index);

/// out[b, :, i, j] = features[b, :, index[b, i, j]]: @param features B x C x N, @param index B x M x k
/// @return B x C x M x k.
torch::Tensor gather_columns(const torch::Tensor& features, const torch::Tensor& index);

/// Ball query: for each centre, its k nearest points of `xyz`; neighbours farther than `radius` are replaced
/// by the nearest one (so every group has k members, and a sparse region repeats its nearest point instead of
/// reaching far away). PointNet++ takes the first k points within the radius in index order instead, padded
/// with the first; nearest-first makes the group independent of the point order.
/// @param centres B x M x 3, @param xyz B x N x 3, k capped at N @return B x M x k (long)
torch::Tensor ball_query(const torch::Tensor& centres, const torch::Tensor& xyz, double radius, std::int64_t k);

}  // namespace pcdist::upsampler
