#pragma once
/// @file sliced_wasserstein.hpp
/// Sliced Wasserstein distance (docs/metrics.md, `swd`), the paper's loss at p = 1.

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/metrics/progress.hpp"

namespace pcdist::metrics {

struct SlicedWassersteinOptions {
  int projections = 100;     ///< L, used when `directions` is empty
  int p = 1;                 ///< 1 or 2
  std::uint64_t seed = 0;    ///< for random_directions(projections, seed)
  Directions directions{};   ///< explicit L by 3 unit directions; overrides projections/seed
  bool compute_gradient = false;    ///< fill the result's gradient (d/dX)
  bool compute_gradient_y = false;  ///< fill its gradient_y (d/dY), from the same projections and sorts
  ProgressCallback progress{};  ///< called with (projections done, L) after each chunk of directions
  /// Masses of the points, each summing to 1 (normalized_weights); empty: uniform 1/#X (1/#Y).
  std::vector<double> x_weights, y_weights;
};

struct SlicedWassersteinResult {
  double value = 0.0;
  Status status = Status::converged;
  int iterations = 0;       ///< projections used (L)
  int threads = 1;          ///< OpenMP threads that ran the projections (1 below the parallel cut-off)
  CloudGradient gradient;   ///< d value / d X through the sorting permutations, #X by 3
  CloudGradient gradient_y;  ///< d value / d Y, #Y by 3
};

/// p = 1: SWD = (1/L) sum_l W_1(theta_l # X, theta_l # Y);
/// p = 2: SWD = ((1/L) sum_l W_2^2(theta_l # X, theta_l # Y))^(1/2).
/// 1D W_p between uniform empirical measures via their quantile functions:
/// W_p^p = int_0^1 |F_X^-1(t) - F_Y^-1(t)|^p dt (for n = m: (1/n) sum_i |x_(i) - y_(i)|^p).
/// With weights a, b the measures are sum_i a_i delta_{theta.x_i} and sum_j b_j delta_{theta.y_j}: the
/// same integral over the merged breakpoints of their cumulative weights (POT's
/// ot.sliced_wasserstein_distance(X, Y, a, b) on the same directions, raised to the same p).
/// @param x  #X by 3 (gradient w.r.t. it);  @param y  #Y by 3 (#X != #Y allowed)
/// @throws std::invalid_argument on empty clouds, NaN/Inf, p not in {1, 2}, L <= 0, bad directions
/// @note O(L (n log n + m log m)) time; memory O(n + m) whatever L: directions are generated and
///   consumed 1024 at a time (the value is the same as with all L at once), 128 at a time with the
///   gradient, whose n by 128 block of coefficients is then the largest buffer.
///   OpenMP over projections, result independent of thread count.
///   Rabin, Peyre, Delon, Bernot, "Wasserstein barycenter and its application to texture mixing",
///   SSVM 2011; Bonneel et al., "Sliced and Radon Wasserstein barycenters of measures", JMIV 2015.
SlicedWassersteinResult sliced_wasserstein(const Cloud& x, const Cloud& y,
                                           const SlicedWassersteinOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// swd: options projections, p, seed; details directions (L by 3)
/// (same directions; the metric is symmetric).
MetricSpec sliced_wasserstein_spec();

}  // namespace pcdist::metrics
