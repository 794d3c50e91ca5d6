#pragma once
// Exact nearest neighbours by blocks: both clouds in Morton order (morton_blocks.hpp), the queries taken
// kLanes at a time (one SIMD lane per query point). A query block first scans the reference blocks at its
// Morton position, then every group and block of the reference whose box could still hold a nearer point
// for one of its lanes: a group by its box-to-box distance against the largest of the lanes' nearest so
// far, a block by the point-to-box distance of every lane at once. The boxes of a block of 8 neighbours in
// Morton order are small, so on scans and uniform clouds most of the #X #Y pairs are never computed, and
// the bookkeeping is shared by 8 queries (the one-query-at-a-time search of morton_blocks.hpp measured
// slower than the brute-force pass at 4096 points).
#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics::morton {

/// For every row i of `query`, the row of `reference` with the smallest float squared distance (ties: the
/// lowest row), the same as the brute-force pass computes. Runs on all OpenMP threads when `parallel`.
/// @param query  n by 3;  @param reference  m by 3 (m >= 1)
/// @param threads  receives the OpenMP team size
/// @return n row indices into reference
/// @note O(n m) in the worst case (all points equidistant), about O(n (log m + k)) for clustered or
///   uniform clouds; memory O(n + m). The same result on any thread count.
std::vector<std::int32_t> block_nearest(const Cloud& query, const Cloud& reference, bool parallel, int& threads);

/// Both directions (the Morton order of each cloud built once).
struct BlockNeighbors {
  std::vector<std::int32_t> x_to_y, y_to_x;
  int threads = 1;  ///< the larger OpenMP team of the two searches
};
BlockNeighbors block_nearest_both(const Cloud& x, const Cloud& y, bool parallel);

}  // namespace pcdist::metrics::morton
