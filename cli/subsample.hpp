#pragma once
// Deterministic subsampling for --equalize.

#include <cstdint>

#include "pcdist/cloud.hpp"

namespace pcdist::cli {

/// `count` distinct points of `cloud`, chosen uniformly by a seeded partial Fisher-Yates shuffle
/// (std::mt19937_64, whose output the C++ standard fixes), kept in their original order.
/// Throws UsageError if count is not in [1, #cloud].
Cloud subsample(const Cloud& cloud, Eigen::Index count, std::uint64_t seed, const char* what);

}  // namespace pcdist::cli
