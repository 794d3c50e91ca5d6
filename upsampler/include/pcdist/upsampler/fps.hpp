#pragma once
/// @file fps.hpp
/// Farthest point sampling (FPS), the N -> N/r down-sampling of the network's Ext stage. Torch-free.

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::upsampler {

/// Greedy farthest point sampling: s_0 = `start`, s_t = argmax_i min_{u<t} ||p_i - p_{s_u}||^2
/// (ties: the lowest index).
/// @param points N by 3
/// @param count m, 1 <= m <= N
/// @param start index of the first sample
/// @return m distinct indices in the order chosen
/// @throws std::invalid_argument for count outside [1, N] or start outside [0, N)
/// @note O(N m) time, O(N) memory; deterministic. Qi et al., "PointNet++", NeurIPS 2017.
std::vector<std::int64_t> farthest_point_sampling(const Cloud& points, std::int64_t count, std::int64_t start = 0);

/// Same on raw row-major float (x, y, z) rows (a contiguous torch tensor's data).
std::vector<std::int64_t> farthest_point_sampling(const float* xyz, std::int64_t n, std::int64_t count,
                                                  std::int64_t start = 0);

}  // namespace pcdist::upsampler
