#include "pcdist/metrics/nearest_neighbors.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include <nanoflann.hpp>
#include <omp.h>

namespace pcdist::metrics {
namespace {

// Brute force is faster than the kd-tree up to about this many pairs (bench/bench_metrics.cpp).
constexpr double kBruteForceMaxPairs = 6.0e7;
// Y is processed in blocks that stay in L1 together with their running column minima.
constexpr Eigen::Index kBlock = 1024;
constexpr int kLanes = 16;

double squared_distance(const Cloud& a, Eigen::Index i, const Cloud& b, Eigen::Index j) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(a(i, k)) - static_cast<double>(b(j, k));
    s += d * d;
  }
  return s;
}

/// Y as structure of arrays, padded to a multiple of kLanes with far-away points.
struct PaddedColumns {
  std::vector<float> x, y, z;
  explicit PaddedColumns(const Cloud& c) {
    const Eigen::Index padded = (c.rows() + kLanes - 1) / kLanes * kLanes;
    x.assign(padded, 1e18f);
    y.assign(padded, 1e18f);
    z.assign(padded, 1e18f);
    for (Eigen::Index j = 0; j < c.rows(); ++j) {
      x[j] = c(j, 0);
      y[j] = c(j, 1);
      z[j] = c(j, 2);
    }
  }
};

/// One pass over all #X x #Y squared distances (float), keeping row and column minima.
/// Ties go to the lowest index in both directions, independent of the thread count.
void brute_force(const Cloud& x, const Cloud& y, std::vector<std::int32_t>& row_index,
                 std::vector<std::int32_t>* col_index) {
  const PaddedColumns cols(y);
  const Eigen::Index n = x.rows();
  const Eigen::Index m_padded = static_cast<Eigen::Index>(cols.x.size());
  row_index.assign(n, 0);
  std::vector<float> row_best(n, std::numeric_limits<float>::infinity());
  const bool want_cols = col_index != nullptr;
  const int threads = omp_get_max_threads();
  std::vector<std::vector<float>> col_best(want_cols ? threads : 0);
  std::vector<std::vector<std::int32_t>> col_arg(want_cols ? threads : 0);

#pragma omp parallel num_threads(threads)
  {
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
      for (Eigen::Index i = 0; i < n; ++i) {
        const float px = x(i, 0), py = x(i, 1), pz = x(i, 2);
        const auto ii = static_cast<std::int32_t>(i);
        alignas(64) float best[kLanes];
        alignas(64) std::int32_t arg[kLanes];
        for (int l = 0; l < kLanes; ++l) {
          best[l] = std::numeric_limits<float>::infinity();
          arg[l] = 0;
        }
        for (Eigen::Index jb = j0; jb < j1; jb += kLanes) {
#pragma omp simd
          for (int l = 0; l < kLanes; ++l) {
            const Eigen::Index j = jb + l;
            const float dx = px - cols.x[j], dy = py - cols.y[j], dz = pz - cols.z[j];
            const float d = dx * dx + dy * dy + dz * dz;
            const bool row_better = d < best[l];
            best[l] = row_better ? d : best[l];
            arg[l] = row_better ? static_cast<std::int32_t>(j) : arg[l];
            if (want_cols) {
              const bool col_better = d < cb[j];
              cb[j] = col_better ? d : cb[j];
              ca[j] = col_better ? ii : ca[j];
            }
          }
        }
        // lanes hold disjoint j; reduce to the smallest d, lowest j on ties
        float b = row_best[i];
        std::int32_t a = row_index[i];
        for (int l = 0; l < kLanes; ++l) {
          if (best[l] < b || (best[l] == b && arg[l] < a)) {
            b = best[l];
            a = arg[l];
          }
        }
        row_best[i] = b;
        row_index[i] = a;
      }
    }
  }

  if (want_cols) {
    const Eigen::Index m = y.rows();
    col_index->assign(m, 0);
    for (Eigen::Index j = 0; j < m; ++j) {
      float b = std::numeric_limits<float>::infinity();
      std::int32_t a = std::numeric_limits<std::int32_t>::max();
      for (int t = 0; t < threads; ++t) {
        if (col_best[t][j] < b || (col_best[t][j] == b && col_arg[t][j] < a)) {
          b = col_best[t][j];
          a = col_arg[t][j];
        }
      }
      (*col_index)[j] = a;
    }
  }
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

std::vector<std::int32_t> kd_tree_search(const Cloud& query, const Cloud& reference) {
  CloudAdaptor adaptor{reference};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<std::int32_t> index(query.rows());
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < query.rows(); ++i) {
    std::uint32_t nearest = 0;
    float dist = 0.0f;
    const float point[3] = {query(i, 0), query(i, 1), query(i, 2)};
    tree.knnSearch(point, 1, &nearest, &dist);
    index[i] = static_cast<std::int32_t>(nearest);
  }
  return index;
}

bool use_brute_force(const Cloud& a, const Cloud& b, NeighborSearch search) {
  if (search == NeighborSearch::automatic) {
    return static_cast<double>(a.rows()) * static_cast<double>(b.rows()) <= kBruteForceMaxPairs;
  }
  return search == NeighborSearch::brute_force;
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
  if (use_brute_force(query, reference, search)) {
    brute_force(query, reference, index, nullptr);
  } else {
    index = kd_tree_search(query, reference);
  }
  return with_distances(std::move(index), query, reference);
}

BidirectionalNeighbors bidirectional_nearest_neighbors(const Cloud& x, const Cloud& y, NeighborSearch search) {
  BidirectionalNeighbors result;
  if (use_brute_force(x, y, search)) {
    std::vector<std::int32_t> forward, backward;
    brute_force(x, y, forward, &backward);
    result.x_to_y = with_distances(std::move(forward), x, y);
    result.y_to_x = with_distances(std::move(backward), y, x);
  } else {
    result.x_to_y = with_distances(kd_tree_search(x, y), x, y);
    result.y_to_x = with_distances(kd_tree_search(y, x), y, x);
  }
  return result;
}

}  // namespace pcdist::metrics
