#pragma once
// Shared machinery of the sliced metrics (SWD, SGW): directions in fixed-size chunks, sorted 1D
// projections, and the loop that sums a per-direction cost (and its gradient) chunk by chunk, so
// memory does not depend on the number of projections L.

#include <cstdint>
#include <string_view>
#include <vector>

#include <omp.h>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/directions.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/metrics/progress.hpp"

namespace pcdist::metrics::detail {

/// The directions of one evaluation, handed out `chunk_size` at a time: the explicit `given` ones
/// (checked up front: finite, unit norm within 1e-6) or, if `given` is empty,
/// random_directions(projections, seed) generated chunk by chunk (DirectionStream), never all L at once.
class DirectionChunks {
 public:
  /// Chunk sizes: for values alone 1024 directions (24 KB; one parallel region each, so few thread
  /// synchronisations); with a gradient 128, bounding its n by 128 block of coefficients (1 KB per point).
  static constexpr int kValueChunk = 1024;
  static constexpr int kGradientChunk = 128;

  /// @throws std::invalid_argument naming `function` and the parameter: projections <= 0 (when
  ///   `given` is empty), a direction that is not a finite unit vector. `given` must outlive this.
  DirectionChunks(const Directions& given, int projections, std::uint64_t seed, std::string_view function,
                  int chunk_size);
  [[nodiscard]] int total() const { return total_; }            ///< L
  [[nodiscard]] int done() const { return done_; }              ///< directions handed out so far
  [[nodiscard]] int chunk_size() const { return chunk_size_; }
  /// The next min(chunk_size, L - done) directions into `chunk`; false (chunk untouched) once all L are out.
  bool next(Directions& chunk);

 private:
  const Directions& given_;
  DirectionStream stream_;
  int chunk_size_;
  int total_ = 0;
  int done_ = 0;
};

/// The spec options both sliced metrics share: "projections" (L, default 100) and "seed".
OptionSpec projections_option();
OptionSpec seed_option();

/// A cloud projected on one direction and argsorted: value[order[0]] <= value[order[1]] <= ...
/// Buffers are reused across calls, one instance per thread.
struct SortedProjection {
  std::vector<double> value;        ///< x_i . theta in double, input order
  std::vector<std::uint32_t> order;  ///< the stable sorting permutation of value

  /// `sort_buffer`: the radix sort's records; the two clouds of one slice share one, which keeps a whole-scan
  /// slice's working set smaller (SWD at 131072 points, 2 threads: ~3 % faster than one buffer per cloud).
  void compute(const Cloud& cloud, const double* theta, std::vector<std::uint64_t>& sort_buffer);
  [[nodiscard]] double sorted(std::size_t rank) const { return value[order[rank]]; }
};

/// What sum_over_directions returns.
struct SlicedSum {
  double sum = 0.0;             ///< sum_l c_l, added in the order l = 0, 1, ..., L - 1
  Eigen::MatrixX3d gradient;    ///< sum_l g_l theta_l^T (#X by 3), g_l = d c_l / d (X theta_l); empty without
  Eigen::MatrixX3d gradient_y;  ///< sum_l h_l theta_l^T (#Y by 3), h_l = d c_l / d (Y theta_l); empty without
  int threads = 1;              ///< size of the OpenMP team that ran the slices
};

/// Which coefficient blocks sum_over_directions keeps: #X rows for d/dX, #Y rows for d/dY (0: none).
struct SlicedGradients {
  Eigen::Index x_rows = 0;
  Eigen::Index y_rows = 0;
};

/// For every direction theta_l of `chunks` (l = 0..L-1), c_l = slice(workspace, theta_l, g_l, h_l) where
/// slice writes d c_l / d (x_k . theta_l) to g_l[k] and d c_l / d (y_k . theta_l) to h_l[k] (zeroed
/// before the call) when they are not null (only for the blocks asked for in `gradients`). Each chunk's
/// slices run in one OpenMP parallel region over directions (a Workspace per thread) if `parallel`; the
/// sums are taken serially in l order after it, so the result depends neither on the thread count nor
/// on the chunk size (the gradients up to the rounding of the blocked product). With one chunk (L <=
/// chunk size) this is one parallel loop, as without chunks. Memory: one chunk of directions and slice
/// values, (#X + #Y) by chunk_size coefficients at most. `progress(done, L)` is called after each chunk.
template <class Workspace, class Slice>
SlicedSum sum_over_directions(DirectionChunks& chunks, SlicedGradients gradients, bool parallel,
                              const ProgressCallback& progress, const Slice& slice) {
  SlicedSum out;
  std::vector<double> value(static_cast<std::size_t>(chunks.chunk_size()));
  const bool gx = gradients.x_rows > 0, gy = gradients.y_rows > 0;
  Eigen::MatrixXd coef_x, coef_y;  // rows by chunk_size: column l = g_l (h_l) of the current chunk
  if (gx) {
    coef_x.resize(gradients.x_rows, chunks.chunk_size());
    out.gradient = Eigen::MatrixX3d::Zero(gradients.x_rows, 3);
  }
  if (gy) {
    coef_y.resize(gradients.y_rows, chunks.chunk_size());
    out.gradient_y = Eigen::MatrixX3d::Zero(gradients.y_rows, 3);
  }
  Directions theta;
  while (chunks.next(theta)) {
    const auto c = static_cast<int>(theta.rows());
    if (gx) coef_x.leftCols(c).setZero();
    if (gy) coef_y.leftCols(c).setZero();
#pragma omp parallel if (parallel)
    {
      Workspace workspace;
      if (omp_get_thread_num() == 0) out.threads = omp_get_num_threads();
#pragma omp for schedule(static)
      for (int l = 0; l < c; ++l)
        value[l] = slice(workspace, theta.row(l).data(), gx ? coef_x.col(l).data() : nullptr,
                         gy ? coef_y.col(l).data() : nullptr);
    }
    for (int l = 0; l < c; ++l) out.sum += value[l];
    if (gx) out.gradient.noalias() += coef_x.leftCols(c) * theta;
    if (gy) out.gradient_y.noalias() += coef_y.leftCols(c) * theta;
    if (progress) progress(chunks.done(), chunks.total());
  }
  return out;
}

}  // namespace pcdist::metrics::detail
