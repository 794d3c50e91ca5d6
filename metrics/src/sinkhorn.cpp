#include "pcdist/metrics/sinkhorn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <omp.h>

#include "parallel_policy.hpp"
#include "pcdist/metrics/validation.hpp"
#include "sinkhorn_kernel.hpp"
#include "sinkhorn_multiscale.hpp"
#include "spec_output.hpp"

// Implementation notes
// --------------------
// * Normalisation. Both clouds are centred on the centre of the bounding box of X u Y and divided
//   by its diagonal L, so internally every squared distance lies in [0, 1] and eps' = eps / L^2.
//   Potentials and values scale back by L^2, gradients by L. This makes the float kernel's
//   accuracy independent of the coordinate scale and offset (lidar coordinates in metres at 50 m
//   behave exactly like the unit cube).
// * Regulariser. eps = 2 blur^2 (default blur 0.1, eps = 0.02 in squared units), or `epsilon` when
//   given: an absolute length, so that it means the same thing on every scan. An earlier default tied
//   eps to the bounding box of X u Y (1e-3 x its squared diagonal): on a lidar street scan that is a
//   blur of ~6.5 m set by a few far returns, at which the divergence tends to half the squared distance
//   between the centroids (Feydy et al. 2019), blind to scan lines, and the kernel is dense. The
//   annealing still starts from the data's extent (eps' = 1 in the normalised units below): that is how
//   the solver gets there, not the problem it solves.
// * Degenerate input. If L = 0 (every point of X and Y identical) every cost is 0 and the plan is
//   a b^T for any eps: the result is returned in closed form (value, objectives, gradient, potentials
//   all 0, zero iterations), with the eps asked for reported.
// * Precision. Exponents s = log2(e) (g_j - C_ij)/eps, their 2^s and partial sums of up to 32 terms
//   per SIMD lane are computed in float when eps' >= 1e-3 and tolerance >= 1e-7, in double otherwise;
//   longer sums always in double. Float doubles the SIMD width (~2x faster). Measured at 4096
//   uniform points: float and double values agree to ~1e-8 relative, and the float kernel still
//   converges to a marginal error of 1e-7 (130 iterations; float rounding of the exponents sets its
//   floor just below), hence the tolerance condition; for eps' < 1e-3 the exponents reach 1/eps' > 1e3
//   and float rounding of them (~1e-4 absolute) would become visible. eps' below 1e-12 is refused: the
//   exponents would leave the range of the vectorised 2^x (and Sinkhorn would need ~1/eps' iterations).
// * Solvers. dense evaluates every kernel entry in every soft-min; multiscale (sinkhorn_multiscale.hpp)
//   sorts both clouds into voxel cells, anneals on the cell centroids while eps > 4 x the target, and
//   then sums each row only over the cell blocks whose log-plan bound is >= -20 eps. Both run the same
//   iteration (annealing, over-relaxation, stopping rule) through the operators below, so they stop
//   at the same marginal error. automatic = multiscale from kSinkhornMultiscaleMinPoints = 4096 points,
//   where it is clearly faster on uniform clouds and ties on scans; at 2048 it already wins a little on
//   uniform clouds but loses a little on scans (measured 2026-12-18, 2 threads, wall, at the former
//   default eps = 1e-3 x squared bbox diagonal, i.e. 3e-3 on the unit cube and ~42 m^2 on a scan,
//   multiscale vs dense): 2048 uniform 0.14 vs 0.16 s, scan
//   pair 0.10 vs 0.09 s; 4096 uniform 0.39 vs 0.57 s (44 % of the entries kept), scan 0.51 vs 0.49 s;
//   8192 uniform 1.01 vs 2.11 s (29 % kept), scan 2.16 vs 2.30 s. On the simulated street scans that
//   eps (42 m^2, blur 6.5 m, on a 200 m x 37 m box whose points crowd around the sensor) kept ~95 % of
//   the entries: the entropic plan itself was that wide, so multiscale only matched dense. At blur 0.1
//   (eps = 0.02 m^2) the scan's plan is local and multiscale keeps a small fraction (docs/benchmarks.md);
//   memory stays O(n + m + kept cell pairs).
// * Determinism. Every potential entry is computed by one thread from a full row; the only
//   reductions (marginal error, value, dual objective) are serial sums over per-row results, so the
//   result does not depend on the thread count.

namespace pcdist::metrics {
namespace {

constexpr std::string_view kFunction = "pcdist::metrics::sinkhorn";
constexpr double kFloatMinEpsilon = 1e-3;    // float kernel only for eps' >= this ...
constexpr double kFloatMinTolerance = 1e-7;  // ... and a tolerance it can reach
constexpr double kMinRelativeEpsilon = 1e-12;  // eps' below this is refused (see Precision)

void validate_options(const SinkhornOptions& o) {
  if (!std::isfinite(o.epsilon) || o.epsilon < 0.0) {
    throw std::invalid_argument(
        fmt::format("{}: epsilon must be finite and >= 0 (0 = 2 blur^2), got {}", kFunction, o.epsilon));
  }
  if (o.epsilon == 0.0 && !(std::isfinite(o.blur) && o.blur > 0.0)) {
    throw std::invalid_argument(fmt::format("{}: blur must be finite and > 0, got {}", kFunction, o.blur));
  }
  if (!std::isfinite(o.scaling_factor) || o.scaling_factor <= 0.0 || o.scaling_factor >= 1.0) {
    throw std::invalid_argument(
        fmt::format("{}: scaling_factor must lie in (0, 1), got {}", kFunction, o.scaling_factor));
  }
  if (o.max_iterations <= 0) {
    throw std::invalid_argument(
        fmt::format("{}: max_iterations must be > 0, got {}", kFunction, o.max_iterations));
  }
  require_positive(o.tolerance, kFunction, "tolerance");
  if (o.solver != SinkhornSolver::automatic && o.solver != SinkhornSolver::dense &&
      o.solver != SinkhornSolver::multiscale) {
    throw std::invalid_argument(fmt::format("{}: solver must be automatic, dense or multiscale, got the value {}",
                                            kFunction, static_cast<int>(o.solver)));
  }
}

/// automatic: dense below kSinkhornMultiscaleMinPoints points (the larger cloud), multiscale from there.
SinkhornSolver resolved_solver(SinkhornSolver requested, Eigen::Index n, Eigen::Index m) {
  if (requested != SinkhornSolver::automatic) return requested;
  return std::max(n, m) >= kSinkhornMultiscaleMinPoints ? SinkhornSolver::multiscale : SinkhornSolver::dense;
}

/// What one soft-min call direction remembers for the next call at the same eps: the exponent
/// offsets col_k it used (log2 units) and its per-row results log2 sum_k 2^(s_ik). The next call
/// bounds each row's new result by the old one plus max_k |col_new_k - col_k| and streams in one pass.
template <class T>
struct SoftminMemory {
  double eps = 0.0;  // 0: nothing remembered
  std::vector<T> col;
  std::vector<double> lse2;
};

/// Largest max_k |col_new_k - col_k| (log2 units) for which the one-pass bound is used: the new sum
/// is then >= 2^-(2 x this) = 2^-56, above the one-pass kernel's 2^-64 trust limit.
constexpr double kMaxExponentDrift = 28.0;

/// The marginals of a weighted problem (all weights > 0, each side summing to 1) and their log2.
struct Marginals {
  std::vector<double> a, b, log2_a, log2_b;
};

/// out_i = -eps (LSE_k(pot_k / eps - |p_i - q_k|^2 / eps) - log |q|): the soft-min (c-transform)
/// of the potential on q against uniform weights 1/|q| (or against w with `log2_weights` = log2 w:
/// LSE_k(pot_k / eps + log w_k - |p_i - q_k|^2 / eps)), for every point of p. With `memory` from
/// the previous call of the same direction at the same eps, rows take the one-pass kernel.
template <class T>
void softmin(const detail::CloudView<T>& p, const detail::CloudView<T>& q, const std::vector<double>& pot, double eps,
             std::vector<double>& out, SoftminMemory<T>* memory = nullptr,
             const std::vector<double>* log2_weights = nullptr) {
  const long n = p.size, m = q.size;
  std::vector<T> col = detail::column_offsets<T>(pot, eps, log2_weights);
  double drift = std::numeric_limits<double>::infinity();
  if (memory != nullptr && memory->eps == eps && memory->col.size() == col.size() &&
      memory->lse2.size() == static_cast<std::size_t>(n)) {
    drift = 0.0;
    for (long k = 0; k < m; ++k) drift = std::max(drift, std::abs(static_cast<double>(col[k]) - memory->col[k]));
  }
  const bool one_pass = drift <= kMaxExponentDrift;
  if (memory != nullptr) memory->lse2.resize(static_cast<std::size_t>(n));
  const detail::Columns<T> cols{{q.x, q.y, q.z, m}, col.data()};
  const auto l = static_cast<T>(std::numbers::log2e / eps);
  const double log2_m = log2_weights == nullptr ? std::log2(static_cast<double>(m)) : 0.0;
#pragma omp parallel if (static_cast<std::int64_t>(n) * m >= parallel::kSinkhornMinKernelEntries)
  {
    std::vector<T> buf;
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      const detail::Row<T> row{p.x[i], p.y[i], p.z[i], l};
      double lse2 = -std::numeric_limits<double>::infinity();
      if (one_pass) lse2 = detail::log2_sum_exp2_below(row, cols, static_cast<T>(memory->lse2[i] + drift));
      if (lse2 == -std::numeric_limits<double>::infinity()) {  // first call, eps changed, or bound too loose
        buf.resize(static_cast<std::size_t>(m));
        lse2 = detail::log2_sum_exp2(row, cols, buf.data());
      }
      if (memory != nullptr) memory->lse2[i] = lse2;
      out[i] = -eps * std::numbers::ln2 * (lse2 - log2_m);
    }
  }
  if (memory != nullptr) {
    memory->eps = eps;
    memory->col = std::move(col);
  }
}

/// sum_i (1/n) |exp((old_i - new_i)/eps) - 1| (or sum_i w_i |...| with `weights`): the L1 marginal error
/// of the plan whose potential on this side is `old` when `fresh` is its soft-min update (serial sum:
/// thread-count independent).
double marginal_error(const std::vector<double>& old_pot, const std::vector<double>& fresh, double eps,
                      const std::vector<double>* weights = nullptr) {
  double err = 0.0;
  if (weights != nullptr) {
    for (std::size_t i = 0; i < old_pot.size(); ++i) err += (*weights)[i] * std::abs(std::expm1((old_pot[i] - fresh[i]) / eps));
    return err;
  }
  for (std::size_t i = 0; i < old_pot.size(); ++i) err += std::abs(std::expm1((old_pot[i] - fresh[i]) / eps));
  return err / static_cast<double>(old_pot.size());
}

/// The eps' of the annealing stages above the target, from the largest normalised cost (1) down.
std::vector<double> annealing_schedule(double eps, const SinkhornOptions& o) {
  std::vector<double> stages;
  if (!o.epsilon_scaling) return stages;
  for (double e = 1.0; e > eps; e *= o.scaling_factor) stages.push_back(e);
  return stages;
}

/// The marginal error at which an annealing stage hands over to the next eps: the tolerance, or 1e-3 when that is
/// looser (a tighter final tolerance is reached at the target eps alone). Measured on two 2048-point subsamples of
/// a KITTI scan at blur 0.1 m to a final 1e-3 (1 thread): stages to 1e-3 took 4849 iterations in all (value 2.7658),
/// to 1e-4 15555 (2.7655), to 1e-2 4230 but 0.17 % off (2.7705), to 1e-1 6851 (2.7704); one iteration per stage
/// was still at a marginal error of 0.4 after 2000 target iterations (value 9.32).
double stage_tolerance(const SinkhornOptions& o) { return std::max(o.tolerance, 1e-3); }

struct PairSolution {
  std::vector<double> f, g;  // normalised units; f = softmin(g) exactly (row marginals exact)
  int iterations = 0;
  double error = 0.0;
  bool converged = false;
};

/// The dense soft-min operators of one pair: every kernel entry, every call (O(n m)); against the
/// weights whose log2 are given (null: uniform).
template <class T>
class DenseOperator {
 public:
  DenseOperator(const detail::CloudView<T>& x, const detail::CloudView<T>& y, const std::vector<double>* log2_a = nullptr,
                const std::vector<double>* log2_b = nullptr)
      : x_(x), y_(y), log2_a_(log2_a), log2_b_(log2_b) {}
  /// g_j = softmin over X of f, for every y_j (the column update)
  void softmin_y(const std::vector<double>& f, double e, std::vector<double>& g) { softmin(y_, x_, f, e, g, &to_y_, log2_a_); }
  /// f_i = softmin over Y of g, for every x_i (self problems: Y = X, g = f)
  void softmin_x(const std::vector<double>& g, double e, std::vector<double>& f) { softmin(x_, y_, g, e, f, &to_x_, log2_b_); }

 private:
  detail::CloudView<T> x_, y_;
  const std::vector<double>* log2_a_;
  const std::vector<double>* log2_b_;
  SoftminMemory<T> to_y_, to_x_;  // the two directions; used from the second call at the same eps
};

/// Over-relaxed Sinkhorn at one eps `e` from s.f, s.g until the marginal error is <= tolerance or `budget`
/// iterations are spent (both counted in s.iterations; s.error, s.converged set). Plain Sinkhorn for the first
/// kRateProbe iterations, which measure the contraction rate r of the error; then f <- f + w (softmin(g) - f),
/// likewise g, with w = 2 / (1 + sqrt(1 - r)), the optimum of the local (linearised) analysis, capped at
/// kMaxOmega and raised as later windows measure r (Thibault, Chizat, Dossal, Papadakis 2021; Lehmann, von Renesse,
/// Sambale, Uschmajew 2021). Near the tolerance and for the final state the f-step is plain again, so the returned f
/// is exactly softmin(g) (exact row marginals) and the error tested against the tolerance is exact.
template <class Op>
void iterate_at(Op& op, PairSolution& s, double e, double tolerance, int budget, const std::vector<double>* b,
                std::vector<double>& g_new, std::vector<double>& f_new) {
  constexpr int kRateProbe = 12, kRateWindow = 50;
  constexpr double kMaxOmega = 1.95;
  op.softmin_y(s.f, e, s.g);
  op.softmin_x(s.g, e, s.f);
  ++s.iterations;
  double omega = 1.0, probe_error = 0.0, best_error = std::numeric_limits<double>::infinity(), window_error = 0.0;
  bool pure = true;  // f == softmin(g) exactly
  s.converged = false;
  for (int k = 1;; ++k) {
    op.softmin_y(s.f, e, g_new);  // also tells the column marginal of (f, g)
    s.error = marginal_error(s.g, g_new, e, b);
    if (pure && s.error <= tolerance) {
      s.converged = true;
      break;
    }
    if (k >= budget) break;
    if (k == 2) probe_error = s.error;
    if (k == kRateProbe && probe_error > 0.0 && s.error < probe_error) {
      const double rate = std::pow(s.error / probe_error, 1.0 / (kRateProbe - 2));
      omega = std::min(kMaxOmega, 2.0 / (1.0 + std::sqrt(1.0 - rate)));
    }
    // Every kRateWindow iterations, the rate rho seen under the current w tells the plain rate r = mu^2 of the
    // linearised iteration, (rho + w - 1)^2 = rho w^2 mu^2 (Young's SOR relation, w below its optimum), and w
    // rises to that r's optimum: the first probe sees the fast transient and underestimates r (on the built-in
    // 2048-point example at blur 0.1 m, 1618 iterations in all instead of 10000 without convergence).
    if (k > kRateProbe && k % kRateWindow == 0 && window_error > 0.0 && s.error < window_error) {
      const double rho = std::pow(s.error / window_error, 1.0 / kRateWindow);
      const double r = std::min(1.0, (rho + omega - 1.0) * (rho + omega - 1.0) / (rho * omega * omega));
      omega = std::max(omega, std::min(kMaxOmega, 2.0 / (1.0 + std::sqrt(1.0 - r))));
    }
    if (k % kRateWindow == 0) window_error = s.error;
    if (s.error > 1e3 * best_error) omega = 1.0;  // relaxation misbehaves: back to plain Sinkhorn
    best_error = std::min(best_error, s.error);
    // Relax only while far from the tolerance; the last steps are plain.
    const double w = s.error > 10.0 * tolerance ? omega : 1.0;
    for (std::size_t j = 0; j < s.g.size(); ++j) s.g[j] += w * (g_new[j] - s.g[j]);
    op.softmin_x(s.g, e, f_new);
    for (std::size_t i = 0; i < s.f.size(); ++i) s.f[i] += w * (f_new[i] - s.f[i]);
    pure = w == 1.0;
    ++s.iterations;
  }
  if (!pure) op.softmin_x(s.g, e, s.f);  // budget exhausted while relaxed: rows exact again
}

/// One annealing stage at eps `e`: plain Sinkhorn until the row marginal error of the plan (f, softmin(f)) is
/// <= tolerance or `budget` iterations are spent. That error comes free with each iteration (the column update
/// makes the plan's columns exact, and the row update's change is its row error), so a stage that is already
/// converged costs one iteration, as without the test. `a` weighs the rows (null: uniform).
template <class Op>
void anneal_stage(Op& op, PairSolution& s, double e, double tolerance, int budget, const std::vector<double>* a,
                  std::vector<double>& f_new) {
  for (int k = 0; k < budget; ++k) {
    op.softmin_y(s.f, e, s.g);
    op.softmin_x(s.g, e, f_new);
    s.error = marginal_error(s.f, f_new, e, a);
    s.f.swap(f_new);
    ++s.iterations;
    if (s.error <= tolerance) break;
  }
}

/// Sinkhorn with the operators of `op` (DenseOperator or detail::MultiscaleOperator) from the potentials (f, g)
/// through the annealing `stages` to the target eps; `a`, `b` weigh the row and column marginal errors (null:
/// uniform).
/// epsilon scaling as Schmitzer (SISC 2019, sec. 3.2): every stage iterates to stage_tolerance before eps shrinks, so
/// each starts near its optimum (one iteration per stage, as GeomLoss's fixed schedule, leaves the target eps far
/// from it when the blur is small against the point spacing; measurements at stage_tolerance).
/// `max_iterations` (what o.max_iterations leaves after any coarse stages) bounds the iterations of all stages
/// together; once it is spent, every stage left and the target get one iteration (status max_iterations).
template <class Op>
PairSolution solve_pair(Op& op, std::vector<double> f, std::vector<double> g, const std::vector<double>& stages,
                        double eps, const SinkhornOptions& o, int max_iterations, const std::vector<double>* a = nullptr,
                        const std::vector<double>* b = nullptr) {
  PairSolution s;
  s.f = std::move(f);
  s.g = std::move(g);
  std::vector<double> g_new(s.g.size()), f_new(s.f.size());
  for (double e : stages) anneal_stage(op, s, e, stage_tolerance(o), std::max(1, max_iterations - s.iterations), a, f_new);
  iterate_at(op, s, eps, o.tolerance, std::max(1, max_iterations - s.iterations), b, g_new, f_new);
  return s;
}

struct SelfSolution {
  std::vector<double> f;  // symmetric potential, normalised units
  double objective = 0.0;  // OT_eps(X, X), normalised units
  int iterations = 0;
  double error = 0.0;
  bool converged = false;
};

/// OT_eps(X, X) by the symmetric averaged iteration f <- (f + softmin(f)) / 2 (Feydy et al. 2019).
/// `op` holds the operators of the pair (X, X); f starts the iteration, `stages` are the annealing stages,
/// `max_iterations` bounds them all together; `a` the weights of X (null: uniform).
template <class Op>
SelfSolution solve_self(Op& op, std::vector<double> f, const std::vector<double>& stages, double eps,
                        const SinkhornOptions& o, int max_iterations, const std::vector<double>* a = nullptr) {
  SelfSolution s;
  const auto n = f.size();
  s.f = std::move(f);
  std::vector<double> t(n);
  auto average = [&] {
    for (std::size_t i = 0; i < n; ++i) s.f[i] = 0.5 * (s.f[i] + t[i]);
  };
  // every stage to stage_tolerance, as solve_pair; max_iterations bounds all stages together
  auto iterate = [&](double e, double tolerance) {
    s.converged = false;
    const int budget = std::max(1, max_iterations - s.iterations);
    for (int k = 0;; ++k) {
      op.softmin_x(s.f, e, t);
      s.error = marginal_error(s.f, t, e, a);  // row (= column) marginal error of the plan (f, f)
      if (s.error <= tolerance) {
        s.converged = true;
        break;
      }
      if (k >= budget) break;
      average();
      ++s.iterations;
    }
  };
  for (double e : stages) iterate(e, stage_tolerance(o));
  iterate(eps, o.tolerance);
  // Dual objective 2 <a, f> - eps (<P, 1> - 1), P the plan of (f, f).
  double mean_f = 0.0, mass = 0.0;
  if (a != nullptr) {
    for (std::size_t i = 0; i < n; ++i) {
      mean_f += (*a)[i] * s.f[i];
      mass += (*a)[i] * std::exp((s.f[i] - t[i]) / eps);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      mean_f += s.f[i];
      mass += std::exp((s.f[i] - t[i]) / eps);
    }
    mean_f /= static_cast<double>(n);
    mass /= static_cast<double>(n);
  }
  s.objective = 2.0 * mean_f - eps * (mass - 1.0);
  return s;
}

/// Soft-max barycentres (and mean costs) of q seen from every point of p under potential pot on q.
/// `threads` (if given) receives the size of the OpenMP team that computed them; `log2_weights` of q
/// weigh its points (null: uniform).
template <class T>
std::vector<detail::Moments> soft_moments_all(const detail::CloudView<T>& p, const detail::CloudView<T>& q, const std::vector<double>& pot,
                                              double eps, int* threads = nullptr,
                                              const std::vector<double>* log2_weights = nullptr) {
  const long n = p.size, m = q.size;
  const std::vector<T> col = detail::column_offsets<T>(pot, eps, log2_weights);
  const detail::Columns<T> cols{{q.x, q.y, q.z, m}, col.data()};
  const auto l = static_cast<T>(std::numbers::log2e / eps);
  std::vector<detail::Moments> out(static_cast<std::size_t>(n));
#pragma omp parallel if (static_cast<std::int64_t>(n) * m >= parallel::kSinkhornMinKernelEntries)
  {
    std::vector<T> buf(static_cast<std::size_t>(m));
    if (threads != nullptr && omp_get_thread_num() == 0) *threads = omp_get_num_threads();
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      out[i] = detail::soft_moments(detail::Row<T>{p.x[i], p.y[i], p.z[i], l}, cols, buf.data());
    }
  }
  return out;
}

/// The problem in normalised units, uniform or with `w` (null: uniform).
template <class T>
SinkhornResult solve(const Cloud& x, const Cloud& y, const double centre[3], double scale, double eps_abs,
                     const SinkhornOptions& o, SinkhornSolver solver, const Marginals* w = nullptr) {
  const double inv_scale = 1.0 / scale;
  const double scale2 = scale * scale;
  const double eps = eps_abs / scale2;  // normalised
  const detail::SoaCloud<T> sx(x, centre, inv_scale), sy(y, centre, inv_scale);  // normalised coordinates
  const auto px = sx.view(), py = sy.view();
  const auto n = static_cast<std::size_t>(x.rows());
  const auto m = static_cast<std::size_t>(y.rows());

  SinkhornResult r;
  r.epsilon = eps_abs;
  r.solver = solver;
  const std::vector<double> stages = annealing_schedule(eps, o);
  const bool multiscale = solver == SinkhornSolver::multiscale;
  // Everything below is in the input order of X and Y; the multiscale operators work in their
  // voxel-sorted order and convert at the end.
  PairSolution pair;
  std::vector<detail::Moments> xy, yx;  // the plan's rows seen from X, its columns seen from Y (gradient_y)
  const std::vector<double>* a = w != nullptr ? &w->a : nullptr;
  const std::vector<double>* b = w != nullptr ? &w->b : nullptr;
  if (multiscale) {
    detail::MultiscaleOperator<T> op(px, &py, eps, a, b);
    std::vector<double> f, g;
    int coarse_iterations = 0;
    const std::vector<double> fine = op.warm_start(stages, f, g, coarse_iterations, stage_tolerance(o), o.max_iterations);
    pair = solve_pair(op, std::move(f), std::move(g), fine, eps, o, o.max_iterations - coarse_iterations,
                      op.x_weights(), op.y_weights());
    pair.iterations += coarse_iterations;
    xy = op.x_to_original(op.moments_x(pair.g, eps, &r.threads));
    if (o.compute_gradient_y) yx = op.y_to_original(op.moments_y(pair.f, eps));
    r.kernel_fraction = op.kernel_fraction();
    r.kept_entries = op.kept_entries();
    r.truncated_mass_bound = detail::MultiscaleOperator<T>::truncated_mass_bound();
    pair.f = op.x_to_original(pair.f);
    pair.g = op.y_to_original(pair.g);
  } else {
    const std::vector<double>* log2_a = w != nullptr ? &w->log2_a : nullptr;
    const std::vector<double>* log2_b = w != nullptr ? &w->log2_b : nullptr;
    DenseOperator<T> op(px, py, log2_a, log2_b);
    r.kept_entries = static_cast<std::int64_t>(n) * static_cast<std::int64_t>(m);
    pair = solve_pair(op, std::vector<double>(n, 0.0), std::vector<double>(m, 0.0), stages, eps, o, o.max_iterations, a, b);
    // Plan rows: P_ij = (1/n) softmax_j(g_j/eps - C_ij/eps), i.e. the plan of (f, g) with f = softmin(g)
    // (weighted: a_i softmax_j(g_j/eps + log b_j - C_ij/eps)).
    xy = soft_moments_all(px, py, pair.g, eps, &r.threads, log2_b);
    if (o.compute_gradient_y) yx = soft_moments_all(py, px, pair.f, eps, nullptr, log2_a);
  }
  r.iterations = pair.iterations;
  r.marginal_error = pair.error;
  bool converged = pair.converged;

  double value = 0.0, mean_f = 0.0, mean_g = 0.0;
  if (w != nullptr) {
    for (std::size_t i = 0; i < n; ++i) {
      value += w->a[i] * xy[i].cost;
      mean_f += w->a[i] * pair.f[i];
    }
    for (std::size_t j = 0; j < m; ++j) mean_g += w->b[j] * pair.g[j];
    r.value = scale2 * value;
    r.regularized_value = scale2 * (mean_f + mean_g);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      value += xy[i].cost;
      mean_f += pair.f[i];
    }
    for (std::size_t j = 0; j < m; ++j) mean_g += pair.g[j];
    r.value = scale2 * value / static_cast<double>(n);
    // Row marginals are exact, so <P, 1> = 1 and the dual objective is <a, f> + <b, g>.
    r.regularized_value = scale2 * (mean_f / static_cast<double>(n) + mean_g / static_cast<double>(m));
  }

  // OT_eps(P, P) for the debiased divergence, with the plan's moments when the gradient needs them.
  auto self_problem = [&](const detail::CloudView<T>& p, bool want_moments, std::vector<detail::Moments>* moments,
                          const std::vector<double>* weights, const std::vector<double>* log2_weights) {
    if (multiscale) {
      detail::MultiscaleOperator<T> op(p, nullptr, eps, weights);
      std::vector<double> f, unused;
      int coarse_iterations = 0;
      const std::vector<double> fine = op.warm_start(stages, f, unused, coarse_iterations, stage_tolerance(o), o.max_iterations);
      SelfSolution self =
          solve_self(op, std::move(f), fine, eps, o, o.max_iterations - coarse_iterations, op.x_weights());
      self.iterations += coarse_iterations;
      if (want_moments) *moments = op.x_to_original(op.moments_x(self.f, eps));
      return self;
    }
    DenseOperator<T> op(p, p, log2_weights, log2_weights);
    SelfSolution self =
        solve_self(op, std::vector<double>(static_cast<std::size_t>(p.size), 0.0), stages, eps, o, o.max_iterations, weights);
    if (want_moments) *moments = soft_moments_all(p, p, self.f, eps, nullptr, log2_weights);
    return self;
  };
  std::vector<detail::Moments> xx, yy;
  if (o.debiased) {
    const SelfSolution self_x = w != nullptr ? self_problem(px, o.compute_gradient, &xx, &w->a, &w->log2_a)
                                             : self_problem(px, o.compute_gradient, &xx, nullptr, nullptr);
    const SelfSolution self_y = w != nullptr ? self_problem(py, o.compute_gradient_y, &yy, &w->b, &w->log2_b)
                                             : self_problem(py, o.compute_gradient_y, &yy, nullptr, nullptr);
    r.iterations += self_x.iterations + self_y.iterations;
    r.marginal_error = std::max({r.marginal_error, self_x.error, self_y.error});
    converged = converged && self_x.converged && self_y.converged;
    r.divergence = r.regularized_value - 0.5 * scale2 * (self_x.objective + self_y.objective);
  }
  r.status = converged ? Status::converged : Status::max_iterations;

  // d/dp_i of the pair (p, q), p = X (rows of P) or Y (columns): 2 sum_j P_ij (p_i - q_j) = (2/#p)(p_i - qbar_i),
  // qbar_i the soft barycentre pq[i]; debiased: minus 2 sum_k P^pp_ik (p_i - p_k), giving (2/#p)(pbar_i - qbar_i).
  // Normalised gradients scale back by L. Weighted: 2 a_i in place of 2 / #p.
  auto gradient_of = [&](const detail::CloudView<T>& p, const std::vector<detail::Moments>& pq,
                         const std::vector<detail::Moments>& pp, const std::vector<double>* weights) {
    const auto rows = static_cast<std::size_t>(p.size);
    CloudGradient grad(p.size, 3);
    const double uniform_factor = 2.0 * scale / static_cast<double>(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      const double factor = weights != nullptr ? 2.0 * scale * (*weights)[i] : uniform_factor;
      const double ox = o.debiased ? pp[i].bx : static_cast<double>(p.x[i]);
      const double oy = o.debiased ? pp[i].by : static_cast<double>(p.y[i]);
      const double oz = o.debiased ? pp[i].bz : static_cast<double>(p.z[i]);
      const auto row = static_cast<Eigen::Index>(i);
      grad(row, 0) = static_cast<float>(factor * (ox - pq[i].bx));
      grad(row, 1) = static_cast<float>(factor * (oy - pq[i].by));
      grad(row, 2) = static_cast<float>(factor * (oz - pq[i].bz));
    }
    return grad;
  };
  if (o.compute_gradient) r.gradient = gradient_of(px, xy, xx, w != nullptr ? &w->a : nullptr);
  if (o.compute_gradient_y) r.gradient_y = gradient_of(py, yx, yy, w != nullptr ? &w->b : nullptr);
  if (o.keep_potentials) {
    r.f = scale2 * Eigen::Map<const Eigen::VectorXd>(pair.f.data(), static_cast<Eigen::Index>(n));
    r.g = scale2 * Eigen::Map<const Eigen::VectorXd>(pair.g.data(), static_cast<Eigen::Index>(m));
  }
  return r;
}

/// The rows of `c` whose weight is > 0, and those weights with their log2.
struct Kept {
  std::vector<Eigen::Index> rows;
  std::vector<double> weights, log2_weights;
};

Kept positive_rows(const std::vector<double>& weights, Eigen::Index rows) {
  Kept k;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double wi = weights.empty() ? 1.0 / static_cast<double>(rows) : weights[static_cast<std::size_t>(i)];
    if (wi > 0.0) {
      k.rows.push_back(i);
      k.weights.push_back(wi);
      k.log2_weights.push_back(std::log2(wi));
    }
  }
  return k;
}

Cloud rows_of(const Cloud& c, const std::vector<Eigen::Index>& rows) {
  Cloud out(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = c.row(rows[r]);
  return out;
}

/// solve<T> on the points of positive weight; their gradients and potentials back in input order
/// (zero-weight points: gradient 0, potential NaN).
template <class T>
SinkhornResult solve_weighted(const Cloud& x, const Cloud& y, const double centre[3], double scale, double eps_abs,
                              const SinkhornOptions& o, SinkhornSolver solver) {
  const Kept kx = positive_rows(o.x_weights, x.rows()), ky = positive_rows(o.y_weights, y.rows());
  const Marginals w{kx.weights, ky.weights, kx.log2_weights, ky.log2_weights};
  SinkhornResult r = solve<T>(rows_of(x, kx.rows), rows_of(y, ky.rows), centre, scale, eps_abs, o, solver, &w);
  auto expand = [](const CloudGradient& g, const std::vector<Eigen::Index>& rows, Eigen::Index total) {
    CloudGradient out = CloudGradient::Zero(total, 3);
    for (std::size_t k = 0; k < rows.size(); ++k) out.row(rows[k]) = g.row(static_cast<Eigen::Index>(k));
    return out;
  };
  auto expand_potential = [](const Eigen::VectorXd& v, const std::vector<Eigen::Index>& rows, Eigen::Index total) {
    Eigen::VectorXd out = Eigen::VectorXd::Constant(total, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < rows.size(); ++k) out(rows[k]) = v(static_cast<Eigen::Index>(k));
    return out;
  };
  if (o.compute_gradient) r.gradient = expand(r.gradient, kx.rows, x.rows());
  if (o.compute_gradient_y) r.gradient_y = expand(r.gradient_y, ky.rows, y.rows());
  if (o.keep_potentials) {
    r.f = expand_potential(r.f, kx.rows, x.rows());
    r.g = expand_potential(r.g, ky.rows, y.rows());
  }
  return r;
}

}  // namespace

const char* to_string(SinkhornSolver solver) {
  switch (solver) {
    case SinkhornSolver::automatic: return "automatic";
    case SinkhornSolver::dense: return "dense";
    case SinkhornSolver::multiscale: return "multiscale";
  }
  return "unknown";
}

SinkhornResult sinkhorn(const Cloud& x, const Cloud& y, const SinkhornOptions& options) {
  require_valid_pair(x, y, kFunction);
  validate_options(options);
  require_weight_counts(options.x_weights, options.y_weights, x, y, kFunction);
  const bool weighted = !options.x_weights.empty() || !options.y_weights.empty();

  // Bounding box of X u Y in double (float differences could overflow).
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::min(static_cast<double>(x.col(k).minCoeff()), static_cast<double>(y.col(k).minCoeff()));
    hi[k] = std::max(static_cast<double>(x.col(k).maxCoeff()), static_cast<double>(y.col(k).maxCoeff()));
  }
  const double centre[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
  const double extent2 =
      (hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]);
  const double eps_abs = options.epsilon > 0.0 ? options.epsilon : 2.0 * options.blur * options.blur;
  if (!(eps_abs > 0.0) || !std::isfinite(eps_abs)) {  // blur^2 under- or overflowing
    throw std::invalid_argument(
        fmt::format("{}: blur {} gives eps = 2 blur^2 = {}, not a positive finite number", kFunction, options.blur, eps_abs));
  }

  const SinkhornSolver solver = resolved_solver(options.solver, x.rows(), y.rows());
  if (!(extent2 > 0.0)) {  // every point identical: C = 0, P = a b^T, everything is 0
    SinkhornResult r;
    r.epsilon = eps_abs;
    r.solver = solver;
    if (options.compute_gradient) r.gradient = CloudGradient::Zero(x.rows(), 3);
    if (options.compute_gradient_y) r.gradient_y = CloudGradient::Zero(y.rows(), 3);
    if (options.keep_potentials) {
      r.f = Eigen::VectorXd::Zero(x.rows());
      r.g = Eigen::VectorXd::Zero(y.rows());
    }
    return r;
  }
  const double scale = std::sqrt(extent2);
  const double relative = eps_abs / extent2;  // eps' (normalised units)
  if (relative < kMinRelativeEpsilon) {
    throw std::invalid_argument(fmt::format(
        "{}: epsilon {} is {:.3g} x the squared bounding-box diagonal ({}), below {}: far too small for "
        "entropic OT (iterations grow like 1/eps); use emd or emd_exact for unregularised transport",
        kFunction, eps_abs, relative, extent2, kMinRelativeEpsilon));
  }
  // eps' >= 1e-3 up to rounding: an eps given as 1e-3 x diag^2 can come back as just below 1e-3 and
  // would go to the 4-8x slower double kernel for no reason of precision
  const bool float_kernel = relative >= kFloatMinEpsilon * (1.0 - 1e-12) && options.tolerance >= kFloatMinTolerance;
  if (weighted) {
    return float_kernel ? solve_weighted<float>(x, y, centre, scale, eps_abs, options, solver)
                        : solve_weighted<double>(x, y, centre, scale, eps_abs, options, solver);
  }
  if (float_kernel) return solve<float>(x, y, centre, scale, eps_abs, options, solver);
  return solve<double>(x, y, centre, scale, eps_abs, options, solver);
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {
namespace {

SinkhornSolver solver_from_word(const std::string& word) {
  if (word == "dense") return SinkhornSolver::dense;
  if (word == "multiscale") return SinkhornSolver::multiscale;
  if (word == "automatic") return SinkhornSolver::automatic;
  throw std::invalid_argument(
      fmt::format("pcdist::metrics::sinkhorn_spec: solver must be automatic, dense or multiscale, got '{}'", word));
}

}  // namespace

MetricSpec sinkhorn_spec() {
  MetricSpec s;
  s.name = "sinkhorn";
  s.title = "Sinkhorn (entropic optimal transport)";
  s.weights = WeightSupport::general;
  s.definition =
      "<P_eps, C> (POT sinkhorn2), or OT_eps = <P,C> + eps KL (regularized), or S_eps = OT_eps(X,Y) - "
      "(OT_eps(X,X) + OT_eps(Y,Y))/2 (debiased); C = squared distances";
  s.options = {
      {.name = "blur", .cli_flag = "blur", .type = OptionType::real, .default_value = 0.1,
       .help = "blur sigma, m: the regulariser is eps = 2 sigma^2 (the default 0.1 m gives 0.02 m^2)", .minimum = 0.0,
       .minimum_exclusive = true},
      {.name = "epsilon", .cli_flag = "epsilon", .type = OptionType::real, .default_value = 0.0,
       .help = "absolute regulariser eps, m^2, instead of blur (0: eps = 2 blur^2)", .minimum = 0.0,
       .excludes = "blur"},
      {.name = "max_iterations", .cli_flag = "sinkhorn-max-iterations", .type = OptionType::integer,
       .default_value = std::int64_t{10000},
       .help = "iterations in all: every annealing stage runs to max(tolerance, 1e-3), the target epsilon to the tolerance",
       .minimum = 1.0,
       .maximum = 2147483647.0},
      {.name = "tolerance", .cli_flag = "sinkhorn-tolerance", .type = OptionType::real, .default_value = 1e-5,
       .help = "stop when the L1 marginal error is at most this", .minimum = 0.0, .minimum_exclusive = true},
      {.name = "debiased", .cli_flag = "debiased", .type = OptionType::boolean, .default_value = false,
       .help = "report the debiased divergence S_eps (0 for X = Y)"},
      {.name = "regularized", .cli_flag = "regularized", .type = OptionType::boolean, .default_value = false,
       .help = "report OT_eps (the value whose gradient is returned) instead of <P_eps, C>"},
      {.name = "solver", .cli_flag = "sinkhorn-solver", .type = OptionType::choice,
       .default_value = std::string("automatic"),
       .help = "dense (all n x m kernel entries), multiscale (truncated cell blocks), automatic (multiscale from "
               "4096 points)",
       .choices = {"automatic", "dense", "multiscale"}},
  };
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, EvaluationRequest request) {
    SinkhornOptions so;
    so.blur = o.real("blur");
    so.epsilon = o.real("epsilon");
    so.max_iterations = static_cast<int>(o.integer("max_iterations"));
    so.tolerance = o.real("tolerance");
    so.debiased = o.boolean("debiased");
    so.solver = solver_from_word(o.word("solver"));
    so.compute_gradient = request.gradient_x;
    so.compute_gradient_y = request.gradient_y;
    so.keep_potentials = request.details;
    so.x_weights = o.weights().x;
    so.y_weights = o.weights().y;
    const bool regularized = o.boolean("regularized");
    auto r = sinkhorn(x, y, so);
    MetricOutput out = detail::spec_output(
        r, {{"epsilon", r.epsilon},
            {"epsilon_source", std::string(so.epsilon > 0.0 ? "epsilon" : "2 blur^2")},
            {"blur", so.blur},
            {"max_iterations", std::int64_t{so.max_iterations}},
            {"tolerance", so.tolerance},
            {"debiased", so.debiased},
            {"regularized", regularized},
            {"cost", std::string("squared_euclidean")},
            {"iterations", std::int64_t{r.iterations}},
            {"solver", o.word("solver")},
            {"solver_used", std::string(to_string(r.solver))},
            {"kernel_fraction", r.kernel_fraction},
            {"kept_entries", r.kept_entries},
            {"truncated_mass_bound", r.truncated_mass_bound},
            {"marginal_error", r.marginal_error},
            {"transport_value", r.value},
            {"regularized_value", r.regularized_value}});
    out.value = so.debiased ? r.divergence : (regularized ? r.regularized_value : r.value);
    if (so.debiased) out.params.push_back({"divergence", r.divergence});
    out.params.push_back({"gradient_of", std::string(so.debiased ? "divergence" : "regularized_value")});
    if (request.details) {
      out.details.vectors = {{"f", std::vector<double>(r.f.data(), r.f.data() + r.f.size())},
                             {"g", std::vector<double>(r.g.data(), r.g.data() + r.g.size())}};
    }
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics
