#pragma once
/// @file chamfer.hpp
/// Chamfer distance (docs/metrics.md, `cd`).

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/nearest_neighbors.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics {

struct ChamferOptions {
  bool squared = true;            ///< d^2 (PyTorch3D, PU-GAN); false: plain d
  bool compute_gradient = false;    ///< fill ChamferResult::gradient (d/dX)
  bool compute_gradient_y = false;  ///< fill ChamferResult::gradient_y (d/dY)
  bool keep_indices = false;        ///< fill the nearest indices and distances
  NeighborSearch search = NeighborSearch::automatic;
  /// Masses of the points, each summing to 1 (normalized_weights); empty: uniform 1/#X (1/#Y).
  std::vector<double> x_weights, y_weights;
};

struct ChamferResult {
  double value = 0.0;     ///< forward + backward
  double forward = 0.0;   ///< mean_x min_y d(x, y)^q
  double backward = 0.0;  ///< mean_y min_x d(x, y)^q
  Status status = Status::converged;
  int iterations = 0;
  std::vector<std::int32_t> nearest_in_y;  ///< #X entries (keep_indices)
  std::vector<std::int32_t> nearest_in_x;  ///< #Y entries (keep_indices)
  std::vector<double> distances_x_to_y;    ///< ||x_i - y_nearest(i)||, #X entries (keep_indices)
  std::vector<double> distances_y_to_x;    ///< ||y_j - x_nearest(j)||, #Y entries (keep_indices)
  CloudGradient gradient;                  ///< d value / d X, #X by 3 (compute_gradient)
  CloudGradient gradient_y;                ///< d value / d Y, #Y by 3 (compute_gradient_y)
  int threads = 1;  ///< OpenMP threads of the nearest-neighbour search (bidirectional_nearest_neighbors)
};

/// Chamfer distance CD(X, Y) = mean_x min_y d(x,y)^2 + mean_y min_x d(x,y)^2 (q = 2 by default,
/// q = 1 with squared = false). With weights a (x_weights), b (y_weights) the means are weighted:
/// sum_i a_i min_y d(x_i,y)^q + sum_j b_j min_x d(x,y_j)^q (and 1/#X, 1/#Y below become a_i, b_j).
/// @param x  #X by 3, the prediction
/// @param y  #Y by 3, the target; #X != #Y allowed
/// @return value, both directional means, optional nearest indices and gradients
///   dCD/dx_i = q d_i^(q-2) (x_i - y_nn(i)) / #X + sum_{j : nn(j) = i} q d_j^(q-2) (x_i - y_j) / #Y
///   and d/dY the same with X and Y swapped (for q = 1 a subgradient, 0 where d = 0).
/// @throws std::invalid_argument on an empty cloud or a NaN/Inf coordinate
/// @note exact neighbours; O(#X #Y) brute force or O((#X + #Y) log) kd-tree; OpenMP; thread safe.
///   Fan, Su, Guibas, "A point set generation network for 3D object reconstruction", CVPR 2017.
ChamferResult chamfer(const Cloud& x, const Cloud& y, const ChamferOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// cd: option squared; params squared, forward, backward; details nearest_in_y, nearest_in_x,
/// distances_x_to_y, distances_y_to_x.
MetricSpec chamfer_spec();

}  // namespace pcdist::metrics
