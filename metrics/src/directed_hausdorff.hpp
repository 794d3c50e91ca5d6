#pragma once
// The directed Hausdorff distances max_x min_y ||x - y|| and max_y min_x ||x - y|| by an early-break
// search (Taha & Hanbury, "An efficient algorithm for calculating the exact Hausdorff distance", TPAMI
// 2015): the search for a point's nearest neighbour stops as soon as some point is closer than the
// largest nearest-neighbour distance found so far (that point cannot attain the maximum). Both clouds
// are put in Morton (z-order) order once; a search starts at the point's Morton position in the other
// cloud and widens from there, skipping blocks of kLanes points whose bounding box is farther than the
// nearest point found. The running maximum starts from 64 points in random order (a high bound early),
// then the rest follow in Morton order (neighbouring searches start next to each other). Exact: the
// values and attaining pairs of a full search.

#include <cstdint>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics {

struct DirectedHausdorff {
  double squared = 0.0;      ///< max_a min_b ||a - b||^2 (the attaining pair's, recomputed in double)
  std::int32_t from = 0;     ///< the attaining point a of the first cloud: the lowest index among equal maxima
  std::int32_t nearest = 0;  ///< its nearest point b of the second: the lowest index among equally near
};

struct EarlyBreakHausdorff {
  DirectedHausdorff forward;   ///< X -> Y (from indexes X, nearest Y)
  DirectedHausdorff backward;  ///< Y -> X (from indexes Y, nearest X)
  int threads = 1;             ///< OpenMP team size
};

/// @param x, y  non-empty, finite (not validated here)
/// @note O(n log n) in typical use; O(#X #Y / kLanes) box tests at worst. Comparisons in float squared
///   distances, as the brute-force nearest-neighbour pass; the result does not depend on the thread count.
EarlyBreakHausdorff early_break_hausdorff(const Cloud& x, const Cloud& y);

}  // namespace pcdist::metrics
