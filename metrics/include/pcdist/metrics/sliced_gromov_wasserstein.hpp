#pragma once
/// @file sliced_gromov_wasserstein.hpp
/// Sliced Gromov-Wasserstein discrepancy (docs/metrics.md, `sgw`).

#include <cstdint>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/metrics/progress.hpp"

namespace pcdist::metrics {

struct SlicedGromovWassersteinOptions {
  int projections = 100;   ///< L, used when `directions` is empty
  std::uint64_t seed = 0;  ///< for random_directions(projections, seed)
  Directions directions{}; ///< explicit L by 3 unit directions; overrides projections/seed
  bool compute_gradient = false;    ///< fill the result's gradient (d/dX)
  bool compute_gradient_y = false;  ///< fill its gradient_y (d/dY), from the same projections and sorts
  ProgressCallback progress{};  ///< called with (projections done, L) after each chunk of directions
};

struct SlicedGromovWassersteinResult {
  double value = 0.0;
  Status status = Status::converged;
  int iterations = 0;      ///< projections used (L)
  int threads = 1;         ///< OpenMP threads that ran the projections (1 below the parallel cut-off)
  CloudGradient gradient;  ///< through the sorting permutations and the chosen branch, #X by 3
  CloudGradient gradient_y;  ///< d value / d Y, #Y by 3
};

/// SGW(X, Y) = (1/L) sum_l min( C(sort x^l, sort y^l), C(sort x^l, reverse sort y^l) ),
/// C(u, v) = (1/n^2) sum_{i,k} ((u_i - u_k)^2 - (v_i - v_k)^2)^2, x^l = X theta_l.
/// Evaluated in O(n) per projection after sorting through power sums of the centred projections.
/// @param x  n by 3;  @param y  n by 3 (#X == #Y required). No root is taken.
/// @throws std::invalid_argument on empty clouds, NaN/Inf, #X != #Y, L <= 0, bad directions
/// @note memory O(n) whatever L (directions in chunks, as sliced_wasserstein); translation invariant;
///   scales as s^4. The identity/anti-identity choice is an upper bound
///   of 1D GW for n > 6 (Beinert, Heiss, Steidl 2022).
///   Vayer, Flamary, Tavenard, Chapel, Courty, "Sliced Gromov-Wasserstein", NeurIPS 2019.
SlicedGromovWassersteinResult sliced_gromov_wasserstein(const Cloud& x, const Cloud& y,
                                                        const SlicedGromovWassersteinOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// sgw: options projections, seed; details directions (L by 3).
MetricSpec sliced_gromov_wasserstein_spec();

}  // namespace pcdist::metrics
