#pragma once
/// @file auction_emd.hpp
/// Earth mover's distance by Bertsekas' forward auction with epsilon scaling (docs/metrics.md, `emd`).

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/ground_cost.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics {

/// The default bid budget per point (max_bids = 0): the auction needs ~40 per point on KITTI crops at
/// the default gap (35-45 measured at 1024-16384 points), so this stops only runs ~100x off the usual.
inline constexpr std::int64_t kDefaultBidsPerPoint = 5000;

struct AuctionEmdOptions {
  GroundCost cost = GroundCost::euclidean;
  /// Stop once the guaranteed gap bound is at most this fraction of the value (per-point cost).
  double relative_gap = 1e-3;
  /// Stop once epsilon is at most this (absolute, cost units); 0 = only relative_gap decides.
  double final_epsilon = 0.0;
  /// Epsilon is multiplied by this after each scaling phase, in (0, 1).
  double epsilon_factor = 0.2;
  /// Total bid budget over all phases; exhausted -> Status::max_bids and a greedy completion (a valid
  /// bijection with an honest gap_bound). 0: the default, kDefaultBidsPerPoint x n (always finite).
  std::int64_t max_bids = 0;
  /// Portable scalar bid kernels instead of the SIMD ones: the same bids and result on every CPU (the
  /// tests compare the two; only slower).
  bool scalar_kernel = false;
  /// Threads that bid at once (at most the OpenMP threads). 1: the sequential (Gauss-Seidel) auction,
  /// the same assignment on every run. > 1: asynchronous bidding by regions of space (whole simulated
  /// scans: 8.6 s on 2 threads against 18.1 s on one, 2026-12-21); the gap guarantee holds, but the
  /// assignment and value can differ between runs within it.
  int bidders = 1;
  bool compute_gradient = false;    ///< fill AuctionEmdResult::gradient (d/dX)
  bool compute_gradient_y = false;  ///< fill AuctionEmdResult::gradient_y (d/dY)
  bool keep_assignment = false;     ///< fill AuctionEmdResult::assignment
  bool keep_prices = false;       ///< fill AuctionEmdResult::prices
};

struct AuctionEmdResult {
  double value = 0.0;  ///< (1/n) sum_i c(x_i, y_phi(i))
  /// converged: gap_bound <= relative_gap x value (or epsilon <= final_epsilon); max_bids: the budget ran
  /// out; max_iterations: 200 phases; precision_limit: double prices cannot resolve a smaller epsilon.
  Status status = Status::converged;
  int iterations = 0;      ///< epsilon-scaling phases run
  std::int64_t bids = 0;   ///< bids placed over all phases
  double epsilon = 0.0;    ///< epsilon of the last phase
  /// Guaranteed: value - gap_bound <= exact EMD <= value (gap_bound = final epsilon, per point).
  double gap_bound = 0.0;
  int bidders = 1;         ///< the most threads that bid at once (AuctionEmdOptions::bidders, as the team ran)
  std::vector<std::int32_t> assignment;  ///< phi: X index -> Y index, a bijection (keep_assignment)
  /// Final object prices p_j in cost units (keep_prices): every person i is assigned within epsilon of
  /// min_j c(x_i, y_j) + p_j, so v_j = -p_j are near-optimal column potentials (emd_exact starts from them).
  std::vector<double> prices;
  CloudGradient gradient;                ///< d value / d X through the assignment, #X by 3
  CloudGradient gradient_y;              ///< d value / d Y: row phi(i) = -gradient row i
};

/// EMD(X, Y) = (1/n) sum_i c(x_i, y_phi(i)), phi the bijection found by the auction.
/// @param x  n by 3;  @param y  n by 3 (#X == #Y required)
/// @return value, the bijection, epsilon, bid count and the bound value <= optimum + epsilon;
///   gradient row i: (x_i - y_phi(i)) / (n ||x_i - y_phi(i)||) (euclidean) or 2 (x_i - y_phi(i)) / n.
/// @throws std::invalid_argument on empty clouds, NaN/Inf, #X != #Y, or bad options
/// @note O(n^2) memory-free bids (costs computed on the fly); bids on one thread unless options.bidders
///   > 1, the dual bound after each phase on all OpenMP threads. With one bidder the same assignment on
///   every CPU and thread count (scalar, AVX2 and AVX-512 kernels compute every cost alike).
///   Bertsekas & Castanon, "Parallel synchronous and asynchronous implementations of the auction
///   algorithm", Parallel Computing 1991 (bidders > 1).
///   Bertsekas, "The auction algorithm: a distributed relaxation method for the assignment problem",
///   Annals of Operations Research 1988; Bertsekas & Castanon 1989 (epsilon scaling).
AuctionEmdResult auction_emd(const Cloud& x, const Cloud& y, const AuctionEmdOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// emd: options relative_gap, max_bids, bidders; params with epsilon, gap_bound, bids, phases; details
/// assignment, prices.
MetricSpec auction_emd_spec();

}  // namespace pcdist::metrics
