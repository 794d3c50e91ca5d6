#pragma once
/// @file hausdorff.hpp
/// Symmetric Hausdorff distance (docs/metrics.md, `hd`).

#include <array>
#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics {

struct HausdorffOptions {
  bool compute_gradient = false;    ///< fill HausdorffResult::gradient (a subgradient, d/dX)
  bool compute_gradient_y = false;  ///< fill HausdorffResult::gradient_y (d/dY)
  bool keep_indices = false;        ///< fill the nearest indices and distances
  /// automatic: the early-break search (Taha & Hanbury 2015; metrics/src/directed_hausdorff.hpp), or
  /// every nearest neighbour when keep_indices; kd_tree / brute_force: every nearest neighbour by that
  /// search (the validation paths). All give the same value and pair.
  NeighborSearch search = NeighborSearch::automatic;
};

struct HausdorffResult {
  double value = 0.0;     ///< max(forward, backward), not squared
  double forward = 0.0;   ///< max_x min_y d(x, y)
  double backward = 0.0;  ///< max_y min_x d(x, y)
  Status status = Status::converged;
  int iterations = 0;
  /// The pair that attains `value`: x_index in X, y_index in Y (its nearest partner).
  std::int32_t x_index = -1;
  std::int32_t y_index = -1;
  std::array<std::int32_t, 2> forward_pair{-1, -1};   ///< (x, y) attaining `forward`
  std::array<std::int32_t, 2> backward_pair{-1, -1};  ///< (x, y) attaining `backward`
  std::vector<std::int32_t> nearest_in_y;  ///< #X entries (keep_indices)
  std::vector<std::int32_t> nearest_in_x;  ///< #Y entries (keep_indices)
  std::vector<double> distances_x_to_y;    ///< ||x_i - y_nearest(i)||, #X entries (keep_indices)
  std::vector<double> distances_y_to_x;    ///< ||y_j - x_nearest(j)||, #Y entries (keep_indices)
  CloudGradient gradient;                  ///< #X by 3 (compute_gradient)
  CloudGradient gradient_y;                ///< #Y by 3 (compute_gradient_y)
  int threads = 1;  ///< OpenMP threads of the search (the larger of the two directions)
};

/// HD(X, Y) = max( max_x min_y d(x,y), max_y min_x d(x,y) ), d Euclidean, not squared.
/// @param x  #X by 3;  @param y  #Y by 3
/// @return value, both directed distances, the attaining pair and optionally subgradients:
///   d/dX: (x_a - y_b) / d(x_a, y_b) in row a for the attaining pair (a, b), zero elsewhere;
///   d/dY: (y_b - x_a) / d(x_a, y_b) in row b.
/// @throws std::invalid_argument on an empty cloud or a NaN/Inf coordinate
/// @note exact. Without keep_indices an early-break search (O(n log n) in typical use, no full
///   nearest-neighbour pass); with it, chamfer's search. Not the PU-GAN evaluation (sum of squared maxima).
///   Taha, Hanbury, "An efficient algorithm for calculating the exact Hausdorff distance", TPAMI 2015.
///   Huttenlocher, Klanderman, Rucklidge, "Comparing images using the Hausdorff distance", TPAMI 1993.
HausdorffResult hausdorff(const Cloud& x, const Cloud& y, const HausdorffOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// hd: no options; params forward, backward; details x_index, y_index (the attaining pair), nearest_in_y,
/// nearest_in_x, distances_x_to_y, distances_y_to_x.
MetricSpec hausdorff_spec();

}  // namespace pcdist::metrics
