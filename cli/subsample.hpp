#pragma once
// Deterministic subsampling for --equalize.

#include <cstdint>

#include "pcdist/cloud.hpp"

namespace pcdist::cli {

/// metrics::subsample (a seeded partial Fisher-Yates shuffle, original order kept) for --equalize.
/// Throws UsageError if count is not in [1, #cloud].
Cloud subsample(const Cloud& cloud, Eigen::Index count, std::uint64_t seed, const char* what);

}  // namespace pcdist::cli
