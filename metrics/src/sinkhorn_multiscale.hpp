#pragma once
/// @file sinkhorn_multiscale.hpp
/// Private: the soft-min operators of the multiscale Sinkhorn solver (SinkhornSolver::multiscale).
///
/// Both clouds (normalised coordinates, sinkhorn.cpp) are sorted by the voxel of a grid of side
/// h = kCellPerBlur sqrt(eps) on [-1/2, 1/2]^3; each occupied voxel is a cell a with a contiguous run of
/// points, a tight bounding box B_a, a weighted centroid and a weight w_a = sum_{i in a} w_i (uniform: |a| / n).
/// * Coarse annealing: while eps_stage > kFineStagesFrom x eps the stages run on the weighted centroids
///   (cells x cells, dense; each to the tolerance, as the fine stages), then both potentials are extrapolated to the points by one c-transform
///   against the other cloud's centroids (as GeomLoss's multiscale scheme: Feydy, "Geometric data
///   analysis, beyond convolutions", PhD thesis 2020, ch. 3; Schmitzer, SISC 2019, sec. 4).
/// * Fine stages: a row i in cell a sums over the columns of the cells b kept for a,
///     keep (a, b)  iff  F_a + G_b - min_{p in B_a, q in B_b} |p - q|^2 >= -tau_build eps,
///   F_a = max_{i in a} f_i, G_b = max_{j in b} g_j: an upper bound of the log-plan term
///   f_i + g_j - C_ij over the block, so a dropped entry has P_ij <= e^-tau_build a_i b_j and a row loses
///   at most e^-tau_build of its mass. The lists are rebuilt at every new eps and whenever the potentials
///   can have raised a block bound by more than (tau_build - tau_keep) eps since the last build
///   (max rise of f plus max rise of g: gauge-invariant), so the neglected
///   relative mass stays <= e^-tau_keep (tau_build = 25, tau_keep = 20). Candidates are found on the
///   grid (cells within the reach sqrt(F_a + max G + tau eps)); kept cells that are consecutive in the
///   sorted order merge into one column range, so the SIMD kernel (sinkhorn_kernel.hpp) streams runs.
/// Memory: the sorted copies, O(cells) per cell, the range lists (<= kept cell pairs) and one row
/// buffer per thread of the largest row's kept length: O(n + m + kept pairs), never n x m.
/// Determinism: every output entry is computed by one thread from its full (kept) row, and lists are
/// built per row cell, so results do not depend on the thread count.

#include <cstdint>
#include <vector>

#include "sinkhorn_kernel.hpp"

namespace pcdist::metrics::detail {

/// One cloud sorted by voxel: points of cell c are [begin[c], begin[c + 1]).
template <class T>
struct VoxelCloud {
  std::vector<T> x, y, z;              ///< sorted coordinates
  std::vector<long> original;          ///< sorted position -> index in the input
  std::vector<std::int64_t> key;       ///< per cell: (ix D + iy) D + iz, increasing
  std::vector<std::int32_t> ix, iy, iz;  ///< per cell: voxel indices
  std::vector<long> begin;             ///< per cell (+ one past the end)
  std::vector<double> lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;  ///< per cell: tight box
  std::vector<T> cx, cy, cz;           ///< per cell: centroid
  std::vector<T> log2_weight;          ///< per cell: log2 of its weight, sum of its points' (uniform: |c| / n)
  std::vector<double> w;               ///< per sorted point: its weight (empty: uniform 1 / n)
  std::vector<double> log2_w;          ///< per sorted point: log2 of its weight (empty: uniform)
  [[nodiscard]] long cells() const { return static_cast<long>(key.size()); }
  [[nodiscard]] long size() const { return static_cast<long>(x.size()); }
};

/// A contiguous run of sorted column points [begin, end).
struct ColumnRange {
  long begin, end;
};

/// Per row cell: the column ranges its rows sum over.
struct BlockLists {
  std::vector<long> first;  ///< ranges of row cell a: [first[a], first[a + 1])
  std::vector<ColumnRange> ranges;
  std::vector<long> length;  ///< per row cell: kept columns
  std::int64_t entries = 0;  ///< sum over rows of kept columns
};

/// What one soft-min direction remembers for the next call at the same eps and lists (as the dense
/// solver's SoftminMemory): the column offsets it used and each row's log2 sum, for the one-pass bound.
template <class T>
struct RowMemory {
  double eps = 0.0;  // 0: nothing remembered
  std::vector<T> col;
  std::vector<double> lse2;
};

/// The soft-min operators of one problem X-Y (or X-X: self) with block-sparse kernels. Potentials
/// passed in and out are in the sorted order of the two VoxelClouds (to_original puts them back).
template <class T>
class MultiscaleOperator {
 public:
  /// @param eps  the target (normalised) eps: sets the cell side. y == nullptr: the self problem X-X.
  /// @param x_weights, y_weights  per-point weights in input order, each > 0 and summing to 1 (null: uniform).
  MultiscaleOperator(const CloudView<T>& x, const CloudView<T>* y, double eps,
                     const std::vector<double>* x_weights = nullptr, const std::vector<double>* y_weights = nullptr);

  /// Runs the coarse annealing stages (those > kFineStagesFrom x eps of `stages`) on the centroids, each until
  /// the cells' L1 marginal error is <= tolerance (at most max_iterations iterations in all; then one per stage),
  /// and extrapolates to point potentials f (sorted X) and g (sorted Y; unused for self). Returns the
  /// stages left for the points; adds the coarse iterations to `iterations`.
  std::vector<double> warm_start(const std::vector<double>& stages, std::vector<double>& f,
                                 std::vector<double>& g, int& iterations, double tolerance, int max_iterations);

  /// g_j = -e log sum_i a_i exp((f_i - C_ij) / e) over the kept blocks, for every (sorted) y_j (a_i = 1/n uniform).
  void softmin_y(const std::vector<double>& f, double e, std::vector<double>& g);
  /// f_i = -e log sum_j b_j exp((g_j - C_ij) / e) over the kept blocks (self: g is f, columns X).
  void softmin_x(const std::vector<double>& g, double e, std::vector<double>& f);

  /// Soft-max moments of the columns seen from every (sorted) row of X under column potential pot,
  /// at e (the plan rows of (softmin(pot), pot)); `threads` receives the OpenMP team size.
  std::vector<Moments> moments_x(const std::vector<double>& pot, double e, int* threads = nullptr);
  /// The same from every (sorted) point of Y under row potential pot on X (the plan's columns); not for self.
  std::vector<Moments> moments_y(const std::vector<double>& pot, double e);

  /// v (sorted order of X or Y) in the input order.
  [[nodiscard]] std::vector<double> x_to_original(const std::vector<double>& v) const;
  [[nodiscard]] std::vector<Moments> x_to_original(const std::vector<Moments>& v) const;
  [[nodiscard]] std::vector<double> y_to_original(const std::vector<double>& v) const;
  [[nodiscard]] std::vector<Moments> y_to_original(const std::vector<Moments>& v) const;
  /// Sorted coordinates of X (for the gradient).
  [[nodiscard]] const VoxelCloud<T>& x_cloud() const { return x_; }
  /// The weights of X and of Y (self: X) in sorted order, for the marginal errors (null: uniform).
  [[nodiscard]] const std::vector<double>* x_weights() const { return x_.w.empty() ? nullptr : &x_.w; }
  [[nodiscard]] const std::vector<double>* y_weights() const {
    return cols_of_x().w.empty() ? nullptr : &cols_of_x().w;
  }
  /// Kept entries / (n m) of the last X-row lists.
  [[nodiscard]] double kernel_fraction() const;
  /// Kept entries of the last X-row lists (sum over rows of their kept columns).
  [[nodiscard]] std::int64_t kept_entries() const;
  /// e^-tau_keep: the most any row (hence the whole plan) loses of its mass to the truncation, relative.
  [[nodiscard]] static double truncated_mass_bound();

 private:
  const VoxelCloud<T>& cols_of_x() const { return self_ ? x_ : y_; }
  void refresh(double e);
  void softmin(const VoxelCloud<T>& rows, const VoxelCloud<T>& cols, const BlockLists& lists,
               const std::vector<double>& pot, double e, std::vector<double>& out, RowMemory<T>& memory) const;
  std::vector<Moments> moments(const VoxelCloud<T>& rows, const VoxelCloud<T>& cols, const BlockLists& lists,
                               const std::vector<double>& pot, double e, int* threads) const;

  bool self_;
  double eps_;  // target eps (normalised)
  double h_;    // cell side
  VoxelCloud<T> x_, y_;
  std::vector<double> f_seen_, g_seen_;    // latest potentials seen or produced (sorted)
  std::vector<double> f_built_, g_built_;  // the potentials the lists were built from
  double built_eps_ = 0.0;                 // 0: no lists yet
  BlockLists x_rows_, y_rows_;             // rows X over columns Y (self: X), and rows Y over X
  RowMemory<T> x_memory_, y_memory_;       // of softmin_x and softmin_y; cleared when lists change
};

extern template class MultiscaleOperator<float>;
extern template class MultiscaleOperator<double>;

}  // namespace pcdist::metrics::detail
