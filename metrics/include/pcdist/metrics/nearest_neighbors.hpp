#pragma once
/// @file nearest_neighbors.hpp
/// Exact nearest neighbours between two clouds: a blocked brute force that computes both directions
/// from one pass over the #X x #Y distances, a Morton block search (8 queries at a time against the boxes
/// of 8-point blocks in Morton order, morton_block_search.hpp), or a nanoflann kd-tree.

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics {

/// Which exact search to use. `automatic`: brute force up to 4e5 pairs #X * #Y (~630 points each), the
/// Morton blocks up to 1.5e9 (~39k each), the kd-tree beyond (where each was measured fastest).
enum class NeighborSearch { automatic, kd_tree, brute_force, morton_blocks };

/// For each query point: the index of its nearest reference point and the squared distance
/// (recomputed in double from the coordinates). Brute force and the Morton blocks break ties (equal
/// float32 squared distances) by the lowest index, alike; the kd-tree returns one of the tied points.
struct NearestNeighbors {
  std::vector<std::int32_t> index;
  std::vector<double> squared_distance;
  int threads = 1;  ///< OpenMP threads that ran the search (1 below the brute force's parallel cut-off)
  /// sqrt(squared_distance), per query point.
  [[nodiscard]] std::vector<double> distance() const;
};

/// Both directions at once.
struct BidirectionalNeighbors {
  NearestNeighbors x_to_y;  ///< #X entries: nearest point of Y for each point of X
  NearestNeighbors y_to_x;  ///< #Y entries: nearest point of X for each point of Y
  int threads = 1;          ///< the larger of the two searches' thread counts
};

/// Nearest point of `reference` for every point of `query`.
/// @param query      #Q by 3, non-empty
/// @param reference  #R by 3, non-empty
/// @note O(#Q log #R) with the kd-tree, O(#Q #R) brute force; OpenMP over query points;
///       the result does not depend on the thread count. Inputs are not validated here.
NearestNeighbors nearest_neighbors(const Cloud& query, const Cloud& reference,
                                   NeighborSearch search = NeighborSearch::automatic);

/// Nearest neighbours X -> Y and Y -> X.
BidirectionalNeighbors bidirectional_nearest_neighbors(const Cloud& x, const Cloud& y,
                                                       NeighborSearch search = NeighborSearch::automatic);

}  // namespace pcdist::metrics
