#pragma once
/// @file dataset_summary.hpp
/// Mean and 95 % bootstrap interval over scans of every number in a list of per-scan JSON results.

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace pcdist::evaluate {

struct DatasetSummary {
  nlohmann::json mean;  ///< the per-scan object's shape, each number replaced by its mean over scans
  nlohmann::json ci95;  ///< the same shape, each number replaced by [low, high] (bootstrap_mean_interval)
};

/// Walks the objects of `scans` (all of the first one's shape): every number that is present and not
/// null in at least one scan is averaged over the scans that have it; arrays are left out.
/// @param resamples, seed for bootstrap_mean_interval (level 0.95)
/// @throws std::invalid_argument for an empty list.
DatasetSummary summarize_scans(const std::vector<nlohmann::json>& scans, int resamples = 2000, std::uint64_t seed = 0);

}  // namespace pcdist::evaluate
