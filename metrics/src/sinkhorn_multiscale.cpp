// Block-sparse soft-min operators of the multiscale Sinkhorn solver (see sinkhorn_multiscale.hpp).

#include "sinkhorn_multiscale.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <omp.h>

#include "parallel_policy.hpp"

namespace pcdist::metrics::detail {
namespace {

// Cell side h = kCellPerBlur sqrt(eps): cells well below the blur length keep the box bound tight
// (a row keeps about (reach + 2 h)^3 / reach^3 of what it needs); smaller cells make shorter column
// runs and more list overhead (kMinPointsPerCell below bounds that).
constexpr double kCellPerBlur = 0.5;
// Truncation: lists keep blocks with bound >= -kTauBuild eps and are rebuilt before the drift of the
// potentials could let a kept-out block reach -kTauKeep eps (sinkhorn_multiscale.hpp).
constexpr double kTauBuild = 25.0;
constexpr double kTauKeep = 20.0;
// Annealing stages above this multiple of the target eps, and above the squared cell side, run on the cell
// centroids: below h^2 the blur is smaller than a cell and the centroids no longer stand for their points (on
// 400 points 1.3 m apart at blur 0.1 m the 16 cells of ~5 m took 2100 coarse iterations, and the points then did
// not converge within the rest of the 10000; stages on the points from h^2 down converge like the dense solver).
constexpr double kFineStagesFrom = 4.0;
// At most 2^20 voxels per axis (keys fit in 60 bits); eps' >= 1e-12 gives h >= 5e-7, about 2^-21.
constexpr std::int64_t kMaxVoxelsPerAxis = std::int64_t{1} << 20;

// Cells hold at least this many points on average (the side grows from kCellPerBlur sqrt(eps) until
// they do): below it the column runs are too short for the SIMD kernel and the per-cell work
// (lists, candidate search) dominates; measured on 2048 uniform points, where sqrt(eps)/2 cells hold
// ~1 point and the solver was 8x slower than dense (2.7 s vs 0.34 s; with this floor 0.43 s).
constexpr double kMinPointsPerCell = 16.0;
// One-pass rows while the column offsets moved by at most this (log2 units), as sinkhorn.cpp.
constexpr double kMaxExponentDrift = 28.0;

std::int64_t voxels_per_axis(double h) {
  return std::min(kMaxVoxelsPerAxis, static_cast<std::int64_t>(std::floor(1.0 / h)) + 2);
}

std::int64_t voxel_index(double coordinate, double h, std::int64_t dims) {
  const auto v = static_cast<std::int64_t>(std::floor((coordinate + 0.5) / h));
  return std::clamp<std::int64_t>(v, 0, dims - 1);
}

/// Number of occupied voxels of side h.
template <class T>
long occupied_voxels(const CloudView<T>& c, double h) {
  const std::int64_t dims = voxels_per_axis(h);
  std::vector<std::int64_t> keys(static_cast<std::size_t>(c.size));
  for (long i = 0; i < c.size; ++i) {
    keys[i] = (voxel_index(static_cast<double>(c.x[i]), h, dims) * dims + voxel_index(static_cast<double>(c.y[i]), h, dims)) *
                  dims +
              voxel_index(static_cast<double>(c.z[i]), h, dims);
  }
  std::sort(keys.begin(), keys.end());
  return static_cast<long>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

/// The cell side: kCellPerBlur sqrt(eps), grown by 1.25x until both clouds average
/// >= kMinPointsPerCell points per occupied cell (or one cell spans the normalised box).
template <class T>
double cell_side(const CloudView<T>& x, const CloudView<T>* y, double eps) {
  double h = std::max(kCellPerBlur * std::sqrt(eps), 1.0 / static_cast<double>(kMaxVoxelsPerAxis - 2));
  auto dense_enough = [&](const CloudView<T>& c) {
    return static_cast<double>(c.size) >= kMinPointsPerCell * static_cast<double>(occupied_voxels(c, h));
  };
  while (h < 1.0 && !(dense_enough(x) && (y == nullptr || dense_enough(*y)))) h *= 1.25;
  return h;
}

/// The cloud sorted by voxel of side h, with its cells; `weights` (input order, null: uniform) weigh the
/// points, the cells (sum of their points') and the centroids.
template <class T>
VoxelCloud<T> voxelize(const CloudView<T>& c, double h, const std::vector<double>* weights) {
  const std::int64_t dims = voxels_per_axis(h);
  const auto n = static_cast<std::size_t>(c.size);
  std::vector<std::pair<std::int64_t, long>> keyed(n);
  for (long i = 0; i < c.size; ++i) {
    const std::int64_t ix = voxel_index(static_cast<double>(c.x[i]), h, dims);
    const std::int64_t iy = voxel_index(static_cast<double>(c.y[i]), h, dims);
    const std::int64_t iz = voxel_index(static_cast<double>(c.z[i]), h, dims);
    keyed[static_cast<std::size_t>(i)] = {(ix * dims + iy) * dims + iz, i};
  }
  std::sort(keyed.begin(), keyed.end());  // (key, index): a total order, so the result is unique
  VoxelCloud<T> v;
  v.x.resize(n);
  v.y.resize(n);
  v.z.resize(n);
  v.original.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const long i = keyed[s].second;
    v.original[s] = i;
    v.x[s] = c.x[i];
    v.y[s] = c.y[i];
    v.z[s] = c.z[i];
  }
  if (weights != nullptr) {
    v.w.resize(n);
    v.log2_w.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      v.w[s] = (*weights)[static_cast<std::size_t>(v.original[s])];
      v.log2_w[s] = std::log2(v.w[s]);
    }
  }
  const double uniform = 1.0 / static_cast<double>(c.size);  // a point's weight without `weights`
  for (std::size_t s0 = 0; s0 < n;) {
    std::size_t s1 = s0;
    while (s1 < n && keyed[s1].first == keyed[s0].first) ++s1;
    const std::int64_t key = keyed[s0].first;
    v.key.push_back(key);
    v.ix.push_back(static_cast<std::int32_t>(key / (dims * dims)));
    v.iy.push_back(static_cast<std::int32_t>((key / dims) % dims));
    v.iz.push_back(static_cast<std::int32_t>(key % dims));
    v.begin.push_back(static_cast<long>(s0));
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300}, sum[3] = {0.0, 0.0, 0.0}, mass = 0.0;
    for (std::size_t s = s0; s < s1; ++s) {
      const double p[3] = {static_cast<double>(v.x[s]), static_cast<double>(v.y[s]), static_cast<double>(v.z[s])};
      const double ws = weights != nullptr ? v.w[s] : uniform;
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
        sum[k] += ws * p[k];
      }
      mass += ws;
    }
    v.lo_x.push_back(lo[0]);
    v.lo_y.push_back(lo[1]);
    v.lo_z.push_back(lo[2]);
    v.hi_x.push_back(hi[0]);
    v.hi_y.push_back(hi[1]);
    v.hi_z.push_back(hi[2]);
    v.cx.push_back(static_cast<T>(sum[0] / mass));
    v.cy.push_back(static_cast<T>(sum[1] / mass));
    v.cz.push_back(static_cast<T>(sum[2] / mass));
    v.log2_weight.push_back(static_cast<T>(std::log2(mass)));
    s0 = s1;
  }
  v.begin.push_back(static_cast<long>(n));
  return v;
}

/// Squared distance between the boxes of cell a of r and cell b of q (0 when they overlap).
template <class T>
double box_gap2(const VoxelCloud<T>& r, long a, const VoxelCloud<T>& q, long b) {
  const double dx = std::max({0.0, q.lo_x[b] - r.hi_x[a], r.lo_x[a] - q.hi_x[b]});
  const double dy = std::max({0.0, q.lo_y[b] - r.hi_y[a], r.lo_y[a] - q.hi_y[b]});
  const double dz = std::max({0.0, q.lo_z[b] - r.hi_z[a], r.lo_z[a] - q.hi_z[b]});
  return dx * dx + dy * dy + dz * dz;
}

/// Per cell: max of pot over its points.
template <class T>
std::vector<double> cell_max(const VoxelCloud<T>& c, const std::vector<double>& pot) {
  std::vector<double> out(static_cast<std::size_t>(c.cells()));
  for (long a = 0; a < c.cells(); ++a) {
    out[a] = *std::max_element(pot.begin() + c.begin[a], pot.begin() + c.begin[a + 1]);
  }
  return out;
}

/// The runs widened to whole SIMD vectors of `lanes` columns: lane_sum (sinkhorn_kernel.hpp) adds a
/// run's last size % lanes terms one by one, each costing about a whole vector step, and runs here are
/// a few dozen columns long. Each run grows at its end into the neighbouring columns (which only adds
/// exact kernel entries) and runs that then touch or overlap merge; only a run that reaches the last
/// column can keep a tail.
std::vector<ColumnRange> padded_to_lanes(const std::vector<ColumnRange>& runs, long lanes, long columns) {
  std::vector<ColumnRange> out;
  out.reserve(runs.size());
  for (ColumnRange r : runs) {
    if (!out.empty() && r.begin <= out.back().end) {
      r = {out.back().begin, std::max(r.end, out.back().end)};
      out.pop_back();
    }
    const long length = (r.end - r.begin + lanes - 1) / lanes * lanes;
    r.end = std::min(columns, r.begin + length);
    out.push_back(r);
  }
  return out;
}

/// The kept column ranges of every row cell of `rows` against `cols` (header: the keep rule), from
/// the row potential pr and the column potential pq at eps e.
template <class T>
BlockLists build_lists(const VoxelCloud<T>& rows, const VoxelCloud<T>& cols, const std::vector<double>& pr,
                       const std::vector<double>& pq, double e, double h) {
  const std::int64_t dims = voxels_per_axis(h);
  const std::vector<double> fa = cell_max(rows, pr), gb = cell_max(cols, pq);
  const double g_max = *std::max_element(gb.begin(), gb.end());
  const double threshold = -kTauBuild * e;
  std::int32_t lo[3] = {std::numeric_limits<std::int32_t>::max(), 0, 0}, hi[3] = {0, 0, 0};
  lo[1] = lo[2] = lo[0];
  for (long b = 0; b < cols.cells(); ++b) {
    lo[0] = std::min(lo[0], cols.ix[b]);
    lo[1] = std::min(lo[1], cols.iy[b]);
    lo[2] = std::min(lo[2], cols.iz[b]);
    hi[0] = std::max(hi[0], cols.ix[b]);
    hi[1] = std::max(hi[1], cols.iy[b]);
    hi[2] = std::max(hi[2], cols.iz[b]);
  }
  std::vector<std::vector<ColumnRange>> local(static_cast<std::size_t>(rows.cells()));
#pragma omp parallel for schedule(dynamic, 8) if (rows.cells() * cols.cells() >= (long{1} << 16))
  for (long a = 0; a < rows.cells(); ++a) {
    std::vector<ColumnRange>& out = local[a];
    const double reach2 = std::max(0.0, fa[a] + g_max - threshold);
    const double reach = std::sqrt(reach2);
    const auto r = static_cast<std::int64_t>(std::min(std::floor(reach / h) + 1.0, static_cast<double>(dims)));
    auto add = [&](long b) {
      const double bound = fa[a] + gb[b] - box_gap2(rows, a, cols, b);
      if (bound < threshold) return;
      if (!out.empty() && out.back().end == cols.begin[b]) {
        out.back().end = cols.begin[b + 1];
      } else {
        out.push_back({cols.begin[b], cols.begin[b + 1]});
      }
    };
    const std::int64_t ax = rows.ix[a], ay = rows.iy[a], az = rows.iz[a];
    for (std::int64_t ix = std::max<std::int64_t>(ax - r, lo[0]); ix <= std::min<std::int64_t>(ax + r, hi[0]); ++ix) {
      const double gx = static_cast<double>(std::max<std::int64_t>(std::abs(ix - ax) - 1, 0)) * h;
      if (gx * gx > reach2) continue;
      for (std::int64_t iy = std::max<std::int64_t>(ay - r, lo[1]); iy <= std::min<std::int64_t>(ay + r, hi[1]); ++iy) {
        const double gy = static_cast<double>(std::max<std::int64_t>(std::abs(iy - ay) - 1, 0)) * h;
        if (gx * gx + gy * gy > reach2) continue;
        const std::int64_t z0 = std::max<std::int64_t>(az - r, lo[2]), z1 = std::min<std::int64_t>(az + r, hi[2]);
        if (z0 > z1) continue;
        const std::int64_t column = (ix * dims + iy) * dims;
        const auto b0 = std::lower_bound(cols.key.begin(), cols.key.end(), column + z0) - cols.key.begin();
        const auto b1 = std::upper_bound(cols.key.begin() + b0, cols.key.end(), column + z1) - cols.key.begin();
        for (auto b = b0; b < b1; ++b) add(static_cast<long>(b));
      }
    }
    if (out.empty()) out.push_back({0, cols.size()});  // cannot happen at consistent potentials; stay safe
  }
  BlockLists lists;
  lists.first.reserve(local.size() + 1);
  lists.length.reserve(local.size());
  for (long a = 0; a < rows.cells(); ++a) {
    lists.first.push_back(static_cast<long>(lists.ranges.size()));
    long length = 0;
    for (const ColumnRange& range : padded_to_lanes(local[a], static_cast<long>(64 / sizeof(T)), cols.size())) {
      lists.ranges.push_back(range);
      length += range.end - range.begin;
    }
    lists.length.push_back(length);
    lists.entries += static_cast<std::int64_t>(length) * (rows.begin[a + 1] - rows.begin[a]);
  }
  lists.first.push_back(static_cast<long>(lists.ranges.size()));
  return lists;
}

/// out_r = -e ln(sum_b w_b exp((pot_b - |p_r - c_b|^2) / e)): the c-transform of a potential on the
/// weighted centroids c_b of `cols`, for the points p_r of `rows` (points or another cloud's centroids).
template <class T>
std::vector<double> coarse_softmin(const CloudView<T>& rows, const VoxelCloud<T>& cols, const std::vector<double>& pot,
                                   double e) {
  std::vector<T> col(pot.size());
  const double l = std::numbers::log2e / e;
  for (std::size_t b = 0; b < pot.size(); ++b) col[b] = static_cast<T>(l * pot[b] + static_cast<double>(cols.log2_weight[b]));
  const Columns<T> q{{cols.cx.data(), cols.cy.data(), cols.cz.data(), cols.cells()}, col.data()};
  std::vector<double> out(static_cast<std::size_t>(rows.size));
#pragma omp parallel if (static_cast<std::int64_t>(rows.size) * cols.cells() >= parallel::kSinkhornMinKernelEntries)
  {
    std::vector<T> buf(static_cast<std::size_t>(cols.cells()));
#pragma omp for schedule(static)
    for (long i = 0; i < rows.size; ++i) {
      const Row<T> row{rows.x[i], rows.y[i], rows.z[i], static_cast<T>(l)};
      out[i] = -e * std::numbers::ln2 * log2_sum_exp2(row, q, buf.data());
    }
  }
  return out;
}

template <class T>
CloudView<T> points_of(const VoxelCloud<T>& c) {
  return {c.x.data(), c.y.data(), c.z.data(), c.size()};
}

template <class T>
CloudView<T> centroids_of(const VoxelCloud<T>& c) {
  return {c.cx.data(), c.cy.data(), c.cz.data(), c.cells()};
}

/// Fills buf with the exponents of the row against every kept range; returns their maximum.
template <class T>
T gather_exponents(const Row<T>& row, const VoxelCloud<T>& cols, const T* col, const ColumnRange* r0,
                   const ColumnRange* r1, T* buf) {
  T mx = -std::numeric_limits<T>::infinity();
  long off = 0;
  for (const ColumnRange* r = r0; r != r1; ++r) {
    const Columns<T> q{{cols.x.data() + r->begin, cols.y.data() + r->begin, cols.z.data() + r->begin, r->end - r->begin},
                       col + r->begin};
    mx = std::max(mx, fill_exponents(row, q, buf + off));
    off += r->end - r->begin;
  }
  return mx;
}

/// The exponent offsets of the columns of `cols` (column_offsets, with their weights when they are weighted).
template <class T>
std::vector<T> voxel_column_offsets(const VoxelCloud<T>& cols, const std::vector<double>& pot, double e) {
  return column_offsets<T>(pot, e, cols.log2_w.empty() ? nullptr : &cols.log2_w);
}

std::vector<double> permuted_back(const std::vector<double>& v, const std::vector<long>& original) {
  std::vector<double> out(v.size());
  for (std::size_t s = 0; s < v.size(); ++s) out[static_cast<std::size_t>(original[s])] = v[s];
  return out;
}

/// max_i (now_i - built_i): how much a potential rose anywhere since the lists were built. The
/// bound f_i + g_j - C_ij of a block rises by at most the sum of the two (signed, so the gauge
/// f + c, g - c moves nothing).
double largest_rise(const std::vector<double>& now, const std::vector<double>& built) {
  double d = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < now.size(); ++i) d = std::max(d, now[i] - built[i]);
  return d;
}

}  // namespace

template <class T>
MultiscaleOperator<T>::MultiscaleOperator(const CloudView<T>& x, const CloudView<T>* y, double eps,
                                          const std::vector<double>* x_weights, const std::vector<double>* y_weights)
    : self_(y == nullptr), eps_(eps), h_(cell_side(x, y, eps)), x_(voxelize(x, h_, x_weights)) {
  if (!self_) y_ = voxelize(*y, h_, y_weights);
  f_seen_.assign(static_cast<std::size_t>(x_.size()), 0.0);
  g_seen_.assign(static_cast<std::size_t>(cols_of_x().size()), 0.0);
}

template <class T>
std::vector<double> MultiscaleOperator<T>::warm_start(const std::vector<double>& stages, std::vector<double>& f,
                                                      std::vector<double>& g, int& iterations, double tolerance,
                                                      int max_iterations) {
  std::vector<double> fine;
  double last_coarse = 0.0;
  const VoxelCloud<T>& yc = cols_of_x();
  std::vector<double> fc(static_cast<std::size_t>(x_.cells()), 0.0), gc(static_cast<std::size_t>(yc.cells()), 0.0);
  for (double e : stages) {
    if (e <= kFineStagesFrom * eps_ || e <= h_ * h_) {
      fine.push_back(e);
      continue;
    }
    // the L1 marginal error of the cells' plan on the side of `cells`: sum_a |a| / n |exp((old_a - fresh_a) / e) - 1|
    const auto cell_error = [e](const VoxelCloud<T>& cells, const std::vector<double>& old, const std::vector<double>& fresh) {
      double err = 0.0;
      for (std::size_t a = 0; a < old.size(); ++a)
        err += std::exp2(static_cast<double>(cells.log2_weight[a])) * std::abs(std::expm1((old[a] - fresh[a]) / e));
      return err;
    };
    const int budget = std::max(1, max_iterations - iterations);
    for (int k = 0; k < budget; ++k) {
      double err = 0.0;
      if (self_) {
        const std::vector<double> t = coarse_softmin(centroids_of(x_), x_, fc, e);
        err = cell_error(x_, fc, t);
        for (std::size_t a = 0; a < fc.size(); ++a) fc[a] = 0.5 * (fc[a] + t[a]);
      } else {
        std::vector<double> fresh = coarse_softmin(centroids_of(y_), x_, fc, e);
        err = cell_error(y_, gc, fresh);
        gc = std::move(fresh);
        fc = coarse_softmin(centroids_of(x_), y_, gc, e);
      }
      ++iterations;
      if (err <= tolerance) break;  // at k = 0: the previous stage's potentials already fit this eps
    }
    last_coarse = e;
  }
  if (last_coarse > 0.0) {
    f = coarse_softmin(points_of(x_), yc, self_ ? fc : gc, last_coarse);
    g = self_ ? f : coarse_softmin(points_of(y_), x_, fc, last_coarse);
  } else {
    f.assign(static_cast<std::size_t>(x_.size()), 0.0);
    g.assign(static_cast<std::size_t>(yc.size()), 0.0);
  }
  f_seen_ = f;
  g_seen_ = g;
  return fine;
}

template <class T>
void MultiscaleOperator<T>::refresh(double e) {
  if (built_eps_ == e) {
    const double drift = self_ ? 2.0 * largest_rise(f_seen_, f_built_)
                               : largest_rise(f_seen_, f_built_) + largest_rise(g_seen_, g_built_);
    if (drift <= (kTauBuild - kTauKeep) * e) return;
  }
  const std::vector<double>& gx = self_ ? f_seen_ : g_seen_;
  x_rows_ = build_lists(x_, cols_of_x(), f_seen_, gx, e, h_);
  if (!self_) y_rows_ = build_lists(y_, x_, g_seen_, f_seen_, e, h_);
  x_memory_.eps = y_memory_.eps = 0.0;  // other lists: the remembered row sums bound nothing
  f_built_ = f_seen_;
  g_built_ = gx;
  built_eps_ = e;
}

template <class T>
void MultiscaleOperator<T>::softmin(const VoxelCloud<T>& rows, const VoxelCloud<T>& cols, const BlockLists& lists,
                                    const std::vector<double>& pot, double e, std::vector<double>& out,
                                    RowMemory<T>& memory) const {
  std::vector<T> col = voxel_column_offsets(cols, pot, e);
  const double l = std::numbers::log2e / e;
  double drift = std::numeric_limits<double>::infinity();
  if (memory.eps == e) {
    drift = 0.0;
    for (std::size_t k = 0; k < col.size(); ++k)
      drift = std::max(drift, std::abs(static_cast<double>(col[k]) - static_cast<double>(memory.col[k])));
  }
  const bool one_pass = drift <= kMaxExponentDrift;
  memory.lse2.resize(static_cast<std::size_t>(rows.size()));
  const double log2_m = cols.log2_w.empty() ? std::log2(static_cast<double>(cols.size())) : 0.0;
  out.resize(static_cast<std::size_t>(rows.size()));
  const T* c = col.data();
#pragma omp parallel if (lists.entries >= parallel::kSinkhornMinKernelEntries)
  {
    std::vector<T> buf;
#pragma omp for schedule(dynamic, 4)
    for (long a = 0; a < rows.cells(); ++a) {
      const ColumnRange* r0 = lists.ranges.data() + lists.first[a];
      const ColumnRange* r1 = lists.ranges.data() + lists.first[a + 1];
      for (long i = rows.begin[a]; i < rows.begin[a + 1]; ++i) {
        const Row<T> row{rows.x[i], rows.y[i], rows.z[i], static_cast<T>(l)};
        double lse2 = -std::numeric_limits<double>::infinity();
        if (one_pass) {  // bounded by the previous result plus the drift: one streaming pass per range
          const auto shift = static_cast<T>(memory.lse2[i] + drift);
          double sum = 0.0;
          for (const ColumnRange* r = r0; r != r1; ++r) {
            const T* __restrict qx = cols.x.data() + r->begin;
            const T* __restrict qy = cols.y.data() + r->begin;
            const T* __restrict qz = cols.z.data() + r->begin;
            const T* __restrict qc = c + r->begin;
            sum += lane_sum<T>(r->end - r->begin, [=](long k) {
              const T dx = row.x - qx[k];
              const T dy = row.y - qy[k];
              const T dz = row.z - qz[k];
              return exp2_nonpositive((qc[k] - shift) - row.l * (dx * dx + dy * dy + dz * dz));
            });
          }
          if (sum >= 0x1p-64 && sum <= 0x1p32) lse2 = static_cast<double>(shift) + std::log2(sum);
        }
        if (lse2 == -std::numeric_limits<double>::infinity()) {  // two passes: maximum, then shifted sum
          buf.resize(static_cast<std::size_t>(lists.length[a]));
          const T mx = gather_exponents(row, cols, c, r0, r1, buf.data());
          const T* __restrict b = buf.data();
          const double sum = lane_sum<T>(lists.length[a], [=](long k) { return exp2_nonpositive(b[k] - mx); });
          lse2 = static_cast<double>(mx) + std::log2(sum);
        }
        memory.lse2[i] = lse2;
        out[i] = -e * std::numbers::ln2 * (lse2 - log2_m);
      }
    }
  }
  memory.eps = e;
  memory.col = std::move(col);
}

template <class T>
void MultiscaleOperator<T>::softmin_y(const std::vector<double>& f, double e, std::vector<double>& g) {
  f_seen_ = f;
  refresh(e);
  softmin(y_, x_, y_rows_, f, e, g, y_memory_);
  g_seen_ = g;
}

template <class T>
void MultiscaleOperator<T>::softmin_x(const std::vector<double>& g, double e, std::vector<double>& f) {
  if (self_) {
    f_seen_ = g;
  } else {
    g_seen_ = g;
  }
  refresh(e);
  softmin(x_, cols_of_x(), x_rows_, g, e, f, x_memory_);
  if (!self_) f_seen_ = f;
}

template <class T>
std::vector<Moments> MultiscaleOperator<T>::moments_x(const std::vector<double>& pot, double e, int* threads) {
  if (self_) {
    f_seen_ = pot;
  } else {
    g_seen_ = pot;
  }
  refresh(e);
  return moments(x_, cols_of_x(), x_rows_, pot, e, threads);
}

template <class T>
std::vector<Moments> MultiscaleOperator<T>::moments_y(const std::vector<double>& pot, double e) {
  f_seen_ = pot;
  refresh(e);
  return moments(y_, x_, y_rows_, pot, e, nullptr);
}

template <class T>
std::vector<Moments> MultiscaleOperator<T>::moments(const VoxelCloud<T>& rows, const VoxelCloud<T>& cols,
                                                    const BlockLists& lists, const std::vector<double>& pot, double e,
                                                    int* threads) const {
  const std::vector<T> col = voxel_column_offsets(cols, pot, e);
  const double l = std::numbers::log2e / e;
  std::vector<Moments> out(static_cast<std::size_t>(rows.size()));
#pragma omp parallel if (lists.entries >= parallel::kSinkhornMinKernelEntries)
  {
    if (threads != nullptr && omp_get_thread_num() == 0) *threads = omp_get_num_threads();
    std::vector<T> buf;
#pragma omp for schedule(dynamic, 4)
    for (long a = 0; a < rows.cells(); ++a) {
      buf.resize(static_cast<std::size_t>(lists.length[a]));
      const ColumnRange* r0 = lists.ranges.data() + lists.first[a];
      const ColumnRange* r1 = lists.ranges.data() + lists.first[a + 1];
      for (long i = rows.begin[a]; i < rows.begin[a + 1]; ++i) {
        const Row<T> row{rows.x[i], rows.y[i], rows.z[i], static_cast<T>(l)};
        const T mx = gather_exponents(row, cols, col.data(), r0, r1, buf.data());
        MomentSums acc;
        long off = 0;
        for (const ColumnRange* r = r0; r != r1; ++r) {
          const long len = r->end - r->begin;
          add_moments(row, cols.x.data() + r->begin, cols.y.data() + r->begin, cols.z.data() + r->begin,
                      buf.data() + off, len, mx, acc);
          off += len;
        }
        out[i] = acc.moments();
      }
    }
  }
  return out;
}

template <class T>
std::vector<double> MultiscaleOperator<T>::x_to_original(const std::vector<double>& v) const {
  return permuted_back(v, x_.original);
}

template <class T>
std::vector<Moments> MultiscaleOperator<T>::x_to_original(const std::vector<Moments>& v) const {
  std::vector<Moments> out(v.size());
  for (std::size_t s = 0; s < v.size(); ++s) out[static_cast<std::size_t>(x_.original[s])] = v[s];
  return out;
}

template <class T>
std::vector<double> MultiscaleOperator<T>::y_to_original(const std::vector<double>& v) const {
  return permuted_back(v, cols_of_x().original);
}

template <class T>
std::vector<Moments> MultiscaleOperator<T>::y_to_original(const std::vector<Moments>& v) const {
  std::vector<Moments> out(v.size());
  for (std::size_t s = 0; s < v.size(); ++s) out[static_cast<std::size_t>(y_.original[s])] = v[s];
  return out;
}

template <class T>
double MultiscaleOperator<T>::kernel_fraction() const {
  return static_cast<double>(x_rows_.entries) /
         (static_cast<double>(x_.size()) * static_cast<double>(cols_of_x().size()));
}

template <class T>
std::int64_t MultiscaleOperator<T>::kept_entries() const {
  return x_rows_.entries;
}

template <class T>
double MultiscaleOperator<T>::truncated_mass_bound() {
  return std::exp(-kTauKeep);
}

template class MultiscaleOperator<float>;
template class MultiscaleOperator<double>;

}  // namespace pcdist::metrics::detail
