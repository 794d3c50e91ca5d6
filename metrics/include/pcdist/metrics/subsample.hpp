#pragma once
/// @file subsample.hpp
/// Deterministic uniform subsampling: equal-size inputs for the metrics that need them (EMD, SGW).

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics {

/// `count` distinct row indices of a cloud of `rows` points, chosen uniformly by a seeded partial
/// Fisher-Yates shuffle (std::mt19937_64, whose output the C++ standard fixes), sorted ascending.
/// @throws std::invalid_argument "subsample: count C not in [1, rows]" otherwise.
/// @note O(rows). The same seed gives the same indices on every platform.
std::vector<Eigen::Index> subsample_indices(Eigen::Index rows, Eigen::Index count, std::uint64_t seed);

/// The rows subsample_indices(#cloud, count, seed) of `cloud`, in their original order.
Cloud subsample(const Cloud& cloud, Eigen::Index count, std::uint64_t seed);

}  // namespace pcdist::metrics
