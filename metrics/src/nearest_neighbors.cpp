#include "pcdist/metrics/nearest_neighbors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <nanoflann.hpp>
#include <omp.h>

#include "morton_block_search.hpp"
#include "morton_blocks.hpp"
#include "parallel_policy.hpp"
#include "simd_lanes.hpp"

namespace pcdist::metrics {
namespace {

// `automatic`: brute force up to this many pairs, the Morton block search up to the next, then the
// kd-tree. Measured one thread, 2026-12-21 (both directions): uniform 256^2 0.015 ms brute force vs
// 0.031 blocks, 1024^2 0.19 vs 0.15; uniform / KITTI patch 4096^2 2.8 ms brute force, 3.3-3.4 kd-tree,
// 1.1-1.2 blocks; simulated scans 32768^2 36 ms kd-tree vs 32 blocks, whole scans (~129k) 139 vs 234.
constexpr double kBruteForceMaxPairs = 4.0e5;
constexpr double kMortonBlocksMaxPairs = 1.5e9;
// Y is processed in blocks that stay in L1 together with their running column minima.
constexpr Eigen::Index kBlock = 1024;

double squared_distance(const Cloud& a, Eigen::Index i, const Cloud& b, Eigen::Index j) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(a(i, k)) - static_cast<double>(b(j, k));
    s += d * d;
  }
  return s;
}

using simd::FloatLanes;
using simd::IntLanes;
using simd::kLanes;
using simd::load;
using simd::PaddedColumns;
using simd::store;

/// Running minimum of one query row over the lanes: best squared distance and its column.
struct RowMin {
  FloatLanes best = simd::broadcast(std::numeric_limits<float>::infinity());
  IntLanes arg = IntLanes{};
  /// Folds the lanes into (value, index) already held for the row: smallest d, then lowest index.
  void reduce_into(float& value, std::int32_t& index) const {
    for (int l = 0; l < kLanes; ++l) {
      if (best[l] < value || (best[l] == value && arg[l] < index)) {
        value = best[l];
        index = arg[l];
      }
    }
  }
};

/// Squared distances from rows i0 and i0 + 1 of X to columns [j0, j1) of Y (two rows share each
/// load of Y and of the column minima). Updates the rows' minima and, if kColumns, the columns'.
template <bool kColumns>
void scan_row_pair(const Cloud& x, Eigen::Index i0, Eigen::Index i1, const PaddedColumns& cols, Eigen::Index j0,
                   Eigen::Index j1, RowMin& r0, RowMin& r1, float* col_best, std::int32_t* col_arg) {
  const FloatLanes ax = simd::broadcast(x(i0, 0)), ay = simd::broadcast(x(i0, 1)), az = simd::broadcast(x(i0, 2));
  const FloatLanes bx = simd::broadcast(x(i1, 0)), by = simd::broadcast(x(i1, 1)), bz = simd::broadcast(x(i1, 2));
  const IntLanes ia = simd::broadcast(static_cast<std::int32_t>(i0)), ib = simd::broadcast(static_cast<std::int32_t>(i1));
  IntLanes jv;
  for (int l = 0; l < kLanes; ++l) jv[l] = static_cast<std::int32_t>(j0) + l;
  for (Eigen::Index j = j0; j < j1; j += kLanes, jv += kLanes) {
    const FloatLanes yx = load(&cols.x[j]), yy = load(&cols.y[j]), yz = load(&cols.z[j]);
    FloatLanes dx = ax - yx, dy = ay - yy, dz = az - yz;
    const FloatLanes da = dx * dx + dy * dy + dz * dz;
    dx = bx - yx, dy = by - yy, dz = bz - yz;
    const FloatLanes db = dx * dx + dy * dy + dz * dz;
    auto better = da < r0.best;
    r0.best = better ? da : r0.best;
    r0.arg = better ? jv : r0.arg;
    better = db < r1.best;
    r1.best = better ? db : r1.best;
    r1.arg = better ? jv : r1.arg;
    if constexpr (kColumns) {
      const auto b_wins = db < da;  // ties keep the lower row i0
      const FloatLanes d = b_wins ? db : da;
      const IntLanes who = b_wins ? ib : ia;
      const FloatLanes cb = load(col_best + j);
      const auto col_better = d < cb;
      store(col_best + j, col_better ? d : cb);
      store(col_arg + j, col_better ? who : load(col_arg + j));
    }
  }
}

/// One pass over all #X x #Y squared distances (float), keeping row and, optionally, column minima.
/// Ties go to the lowest index in both directions, independent of the thread count.
/// @return the size of the OpenMP team that ran the pass
int brute_force(const Cloud& x, const Cloud& y, std::vector<std::int32_t>& row_index,
                 std::vector<std::int32_t>* col_index) {
  const PaddedColumns cols(y);
  const Eigen::Index n = x.rows();
  const Eigen::Index m_padded = static_cast<Eigen::Index>(cols.x.size());
  const Eigen::Index pairs = (n + 1) / 2;  // row pairs (i, i + 1); an odd last row pairs with itself
  row_index.assign(n, 0);
  std::vector<float> row_best(n, std::numeric_limits<float>::infinity());
  const bool want_cols = col_index != nullptr;
  // below ~4M pairs (~1 ms) a second thread costs more in start-up and barriers than it saves
  const int requested = static_cast<double>(n) * static_cast<double>(m_padded) < parallel::kSearchMinPairs ? 1 : omp_get_max_threads();
  // per-thread column minima, sized by the team actually running (1 when called inside another
  // parallel region, whatever omp_get_max_threads says)
  std::vector<std::vector<float>> col_best;
  std::vector<std::vector<std::int32_t>> col_arg;
  int threads = 1;

#pragma omp parallel num_threads(requested)
  {
#pragma omp single
    {
      threads = omp_get_num_threads();
      const auto team = static_cast<std::size_t>(threads);
      col_best.resize(want_cols ? team : 0);
      col_arg.resize(want_cols ? team : 0);
    }  // implicit barrier: the buffers exist before anyone uses them
    const int t = omp_get_thread_num();
    float* cb = nullptr;
    std::int32_t* ca = nullptr;
    if (want_cols) {
      col_best[t].assign(m_padded, std::numeric_limits<float>::infinity());
      col_arg[t].assign(m_padded, std::numeric_limits<std::int32_t>::max());
      cb = col_best[t].data();
      ca = col_arg[t].data();
    }
    for (Eigen::Index j0 = 0; j0 < m_padded; j0 += kBlock) {
      const Eigen::Index j1 = std::min(m_padded, j0 + kBlock);
#pragma omp for schedule(static)
      for (Eigen::Index pair = 0; pair < pairs; ++pair) {
        const Eigen::Index i0 = 2 * pair, i1 = std::min(i0 + 1, n - 1);
        RowMin r0, r1;
        if (want_cols) {
          scan_row_pair<true>(x, i0, i1, cols, j0, j1, r0, r1, cb, ca);
        } else {
          scan_row_pair<false>(x, i0, i1, cols, j0, j1, r0, r1, cb, ca);
        }
        r0.reduce_into(row_best[i0], row_index[i0]);
        if (i1 != i0) r1.reduce_into(row_best[i1], row_index[i1]);
      }
    }
  }

  if (want_cols) {
    const Eigen::Index m = y.rows();
    col_index->assign(m, 0);
    for (Eigen::Index j = 0; j < m; ++j) {
      float b = std::numeric_limits<float>::infinity();
      std::int32_t a = std::numeric_limits<std::int32_t>::max();
      for (std::size_t t = 0; t < col_best.size(); ++t) {
        if (col_best[t][j] < b || (col_best[t][j] == b && col_arg[t][j] < a)) {
          b = col_best[t][j];
          a = col_arg[t][j];
        }
      }
      (*col_index)[j] = a;
    }
  }
  return threads;
}

/// nanoflann dataset adaptor over a Cloud (no copy).
struct CloudAdaptor {
  const Cloud& cloud;
  [[nodiscard]] size_t kdtree_get_point_count() const { return static_cast<size_t>(cloud.rows()); }
  [[nodiscard]] float kdtree_get_pt(size_t i, size_t k) const {
    return cloud(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*bb*/) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                                   CloudAdaptor, 3, std::uint32_t>;

/// A kd-tree over a reference cloud (leaves of 16 points).
struct ReferenceTree {
  CloudAdaptor adaptor;
  KdTree tree;
  explicit ReferenceTree(const Cloud& reference)
      : adaptor{reference}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
  ReferenceTree(const ReferenceTree&) = delete;  // the tree points into adaptor
  ReferenceTree& operator=(const ReferenceTree&) = delete;
};

/// Nearest point of the tree's reference for every query point; `threads` receives the OpenMP team size.
/// The queries run in Morton order, so consecutive searches walk the same tree nodes (in cache):
/// 20 % less time at 131072 points than the input order of a random subset (2026-12-18).
std::vector<std::int32_t> kd_tree_search(const Cloud& query, const ReferenceTree& reference, int& threads) {
  const std::vector<std::int32_t> order = morton::MortonCloud::rows_of(
      morton::MortonCloud::sorted_keys(query, morton::MortonGrid(query, reference.adaptor.cloud)));
  std::vector<std::int32_t> index(query.rows());
#pragma omp parallel
  {
#pragma omp single nowait
    threads = omp_get_num_threads();
#pragma omp for schedule(static)
    for (Eigen::Index k = 0; k < query.rows(); ++k) {
      const Eigen::Index i = order[static_cast<std::size_t>(k)];
      std::uint32_t nearest = 0;
      float dist = 0.0f;
      const float point[3] = {query(i, 0), query(i, 1), query(i, 2)};
      reference.tree.knnSearch(point, 1, &nearest, &dist);
      index[i] = static_cast<std::int32_t>(nearest);
    }
  }
  return index;
}

bool parallel_blocks(const Cloud& a, const Cloud& b) {
  return static_cast<double>(a.rows()) * static_cast<double>(b.rows()) >= parallel::kSearchMinPairs;
}

/// The search `automatic` stands for at these sizes (else `search` itself).
NeighborSearch resolve(const Cloud& a, const Cloud& b, NeighborSearch search) {
  if (search != NeighborSearch::automatic) return search;
  const double pairs = static_cast<double>(a.rows()) * static_cast<double>(b.rows());
  if (pairs <= kBruteForceMaxPairs) return NeighborSearch::brute_force;
  return pairs <= kMortonBlocksMaxPairs ? NeighborSearch::morton_blocks : NeighborSearch::kd_tree;
}

NearestNeighbors with_distances(std::vector<std::int32_t> index, const Cloud& query, const Cloud& reference) {
  NearestNeighbors nn;
  nn.squared_distance.resize(index.size());
  for (Eigen::Index i = 0; i < query.rows(); ++i) {
    nn.squared_distance[i] = squared_distance(query, i, reference, index[i]);
  }
  nn.index = std::move(index);
  return nn;
}

}  // namespace

NearestNeighbors nearest_neighbors(const Cloud& query, const Cloud& reference, NeighborSearch search) {
  std::vector<std::int32_t> index;
  int threads = 1;
  const NeighborSearch method = resolve(query, reference, search);
  if (method == NeighborSearch::morton_blocks) {
    index = morton::block_nearest(query, reference, parallel_blocks(query, reference), threads);
  } else if (method == NeighborSearch::brute_force) {
    threads = brute_force(query, reference, index, nullptr);
  } else {
    index = kd_tree_search(query, ReferenceTree(reference), threads);
  }
  NearestNeighbors nn = with_distances(std::move(index), query, reference);
  nn.threads = threads;
  return nn;
}

BidirectionalNeighbors bidirectional_nearest_neighbors(const Cloud& x, const Cloud& y, NeighborSearch search) {
  BidirectionalNeighbors result;
  const NeighborSearch method = resolve(x, y, search);
  if (method == NeighborSearch::morton_blocks) {
    morton::BlockNeighbors both = morton::block_nearest_both(x, y, parallel_blocks(x, y));
    result.x_to_y = with_distances(std::move(both.x_to_y), x, y);
    result.y_to_x = with_distances(std::move(both.y_to_x), y, x);
    result.x_to_y.threads = result.y_to_x.threads = both.threads;
  } else if (method == NeighborSearch::brute_force) {
    std::vector<std::int32_t> forward, backward;
    const int threads = brute_force(x, y, forward, &backward);
    result.x_to_y = with_distances(std::move(forward), x, y);
    result.y_to_x = with_distances(std::move(backward), y, x);
    result.x_to_y.threads = result.y_to_x.threads = threads;
  } else {
    // both trees at once (each build is serial: 10-17 ms at 131072 points)
    std::unique_ptr<ReferenceTree> x_tree, y_tree;
#pragma omp parallel sections
    {
#pragma omp section
      y_tree = std::make_unique<ReferenceTree>(y);
#pragma omp section
      x_tree = std::make_unique<ReferenceTree>(x);
    }
    int forward_threads = 1, backward_threads = 1;
    result.x_to_y = with_distances(kd_tree_search(x, *y_tree, forward_threads), x, y);
    result.y_to_x = with_distances(kd_tree_search(y, *x_tree, backward_threads), y, x);
    result.x_to_y.threads = forward_threads;
    result.y_to_x.threads = backward_threads;
  }
  result.threads = std::max(result.x_to_y.threads, result.y_to_x.threads);
  return result;
}

std::vector<double> NearestNeighbors::distance() const {
  std::vector<double> d(squared_distance.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::sqrt(squared_distance[i]);
  return d;
}

}  // namespace pcdist::metrics
