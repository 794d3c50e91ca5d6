#pragma once
/// @file ground_cost.hpp
/// Ground cost c(x, y) of the assignment metrics (auction EMD, exact EMD).

namespace pcdist::metrics {

enum class GroundCost {
  euclidean,          ///< c = ||x - y||_2 (the default of `emd`, docs/metrics.md)
  squared_euclidean,  ///< c = ||x - y||_2^2
};

}  // namespace pcdist::metrics
