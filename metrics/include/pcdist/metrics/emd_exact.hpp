#pragma once
/// @file emd_exact.hpp
/// Exact EMD through an optimal assignment (docs/metrics.md, `emd_exact`), for validation.

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/ground_cost.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics {

struct EmdExactOptions {
  GroundCost cost = GroundCost::euclidean;
  bool compute_gradient = false;    ///< fill EmdExactResult::gradient (d/dX)
  bool compute_gradient_y = false;  ///< fill EmdExactResult::gradient_y (d/dY)
  bool keep_assignment = false;
  /// Start Jonker-Volgenant from the auction's final prices (near-optimal duals) instead of its column
  /// reduction: same optimum, much shorter augmenting paths on real-scan patches.
  bool warm_start = true;
};

struct EmdExactResult {
  double value = 0.0;  ///< (1/n) sum_i c(x_i, y_phi*(i)), phi* optimal
  Status status = Status::converged;
  int iterations = 0;                    ///< augmenting paths
  std::vector<std::int32_t> assignment;  ///< optimal phi: X index -> Y index (keep_assignment)
  CloudGradient gradient;                ///< through the optimal assignment, #X by 3
  CloudGradient gradient_y;              ///< row phi(i) = -gradient row i, #Y by 3
};

/// Exact EMD by a shortest-augmenting-path assignment solver (Jonker-Volgenant family), started by
/// default from the auction's prices (warm_start; the result is the exact optimum either way).
/// @param x  n by 3;  @param y  n by 3 (#X == #Y required)
/// @throws std::invalid_argument on empty clouds, NaN/Inf, #X != #Y
/// @note O(n^3) worst case, O(n) memory beyond the cost rows computed on the fly; practical to ~8k.
///   Jonker & Volgenant, "A shortest augmenting path algorithm for dense and sparse linear
///   assignment problems", Computing 1987.
EmdExactResult emd_exact(const Cloud& x, const Cloud& y, const EmdExactOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// emd_exact: option warm_start; params with augmentations; details gap_bound (0), assignment.
MetricSpec emd_exact_spec();

}  // namespace pcdist::metrics
