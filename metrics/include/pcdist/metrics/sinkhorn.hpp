#pragma once
/// @file sinkhorn.hpp
/// Entropic optimal transport by log-domain Sinkhorn (docs/metrics.md, `sinkhorn`).

#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/status.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics {

/// How the soft-min passes are evaluated (sinkhorn_multiscale.hpp). Both solve the same problem to the
/// same tolerance; they differ only in which kernel entries they evaluate.
enum class SinkhornSolver {
  automatic,   ///< dense below kSinkhornMultiscaleMinPoints points (max(n, m)), multiscale from there on
  dense,       ///< every entry of the n x m kernel, every iteration: O(n m) per iteration
  multiscale,  ///< voxel-cell clustering, coarse annealing, then a block-sparse kernel truncated at e^-tau
};

/// automatic switches to multiscale at max(n, m) >= this: the first size where it was not slower than
/// dense on uniform clouds or lidar scans (measurements in sinkhorn.cpp).
inline constexpr long kSinkhornMultiscaleMinPoints = 4096;

/// "automatic", "dense", "multiscale".
const char* to_string(SinkhornSolver solver);

struct SinkhornOptions {
  /// Blur sigma, in the clouds' units (metres for lidar): the regulariser is eps = 2 sigma^2 (with
  /// this cost C_ij = ||x_i - y_j||^2, the entropic plan's kernel is exp(-||x - y||^2 / (2 sigma^2)), a
  /// Gaussian of standard deviation sigma). The default 0.1 gives eps = 0.02. It is an absolute length:
  /// it does not follow the data's extent (a few far lidar returns would otherwise set it).
  double blur = 0.1;
  /// Absolute regulariser eps in squared units; > 0 overrides blur (0 = use blur).
  double epsilon = 0.0;
  bool epsilon_scaling = true;   ///< anneal eps from ~extent^2 (the data's extent) down to the target eps
  double scaling_factor = 0.5;   ///< eps multiplier between annealing stages, in (0, 1)
  /// Iterations in all, annealing stages included. Each stage runs until its marginal error is <= max(tolerance,
  /// 1e-3) (Schmitzer's epsilon scaling), the target eps until it is <= tolerance; once the budget is spent every
  /// stage left and the target get one iteration, and status is max_iterations.
  int max_iterations = 10000;
  double tolerance = 1e-5;       ///< stop when the L1 marginal error sum_j |P^T 1 - b|_j <= tolerance
  bool debiased = false;         ///< also compute the debiased divergence S_eps
  bool compute_gradient = false; ///< gradient of regularized_value (or of divergence when debiased), d/dX
  bool compute_gradient_y = false;  ///< the same, d/dY, from the same solves
  bool keep_potentials = false;  ///< fill f and g
  SinkhornSolver solver = SinkhornSolver::automatic;
  /// Marginals a (X) and b (Y), each summing to 1 (normalized_weights); empty: uniform 1/n (1/m).
  /// Both solvers take weights (multiscale: weighted cells and centroids; automatic picks by size as uniform).
  std::vector<double> x_weights, y_weights;
};

struct SinkhornResult {
  double value = 0.0;              ///< <P_eps, C>, C_ij = ||x_i - y_j||^2 (equals POT ot.sinkhorn2)
  double regularized_value = 0.0;  ///< OT_eps = <P, C> + eps KL(P | a b^T) = <a, f> + <b, g> at the optimum
  double divergence = 0.0;         ///< S_eps = OT_eps(X,Y) - OT_eps(X,X)/2 - OT_eps(Y,Y)/2 (debiased)
  double epsilon = 0.0;            ///< the absolute eps used
  double marginal_error = 0.0;     ///< L1 error of the column marginal at exit
  Status status = Status::converged;
  int iterations = 0;              ///< Sinkhorn iterations, all stages together
  int threads = 1;                 ///< OpenMP threads of the X-Y plan pass (1 below the parallel cut-off)
  SinkhornSolver solver = SinkhornSolver::dense;  ///< the solver that ran (never automatic)
  /// Fraction of the n x m kernel entries the X-Y plan pass evaluated (1 for dense; multiscale: the
  /// kept cell blocks at the target eps).
  double kernel_fraction = 1.0;
  std::int64_t kept_entries = 0;   ///< the kernel entries of the X-Y plan pass (dense: n m)
  /// Bound on the plan's mass lost to the truncation, relative to its total (1): dense 0; multiscale e^-20
  /// (every row loses at most that fraction of its mass).
  double truncated_mass_bound = 0.0;
  Eigen::VectorXd f, g;            ///< dual potentials (keep_potentials)
  CloudGradient gradient;          ///< row i: 2 sum_j P_ij (x_i - y_j) (minus the X-X term when debiased)
  CloudGradient gradient_y;        ///< row j: 2 sum_i P_ij (y_j - x_i) (minus the Y-Y term when debiased)
};

/// Entropic OT between the measures sum_i a_i delta_{x_i} and sum_j b_j delta_{y_j} (uniform a = 1/n, b = 1/m
/// unless x_weights / y_weights are given) with squared Euclidean cost.
/// P_eps = argmin_P <P, C> + eps KL(P | a b^T) over couplings of a and b, C_ij = ||x_i - y_j||^2.
/// value = <P_eps, C> (POT `ot.sinkhorn2(a, b, C, eps, method='sinkhorn_log')`); regularized_value =
/// OT_eps(X, Y) = <a, f> + <b, g>; with debiased, divergence = OT_eps(X,Y) - OT_eps(X,X)/2 - OT_eps(Y,Y)/2.
/// eps: `epsilon` when it is > 0, else 2 blur^2 (default blur 0.1: eps = 0.02); if every point coincides
/// the result is 0 in closed form.
/// GeomLoss (`SamplesLoss("sinkhorn", p=2, blur=s)`) uses the cost ||x - y||^2 / 2 and eps = s^2, i.e.
/// the same problem divided by 2: at blur s here (eps = 2 s^2, cost ||x - y||^2) the plan P_eps is
/// GeomLoss's at blur s, and every value is exactly 2x GeomLoss's at the same blur: regularized_value
/// = 2x its loss with debias=False (OT_eps), divergence = 2x its loss with debias=True (S_eps), and value
/// = 2x <P, ||x - y||^2 / 2> of that plan (which GeomLoss does not return).
/// @param x  #X by 3 (gradient w.r.t. it);  @param y  #Y by 3 (#X != #Y allowed)
/// @return gradient (compute_gradient), #X by 3, with eps held fixed: without debiased it is the
///   gradient of regularized_value, row i = 2 sum_j P_ij (x_i - y_j) (envelope theorem; NOT the
///   gradient of value = <P, C>, whose plan also moves); with debiased it is the gradient of
///   divergence, row i = 2 sum_j P^XY_ij (x_i - y_j) - 2 sum_k P^XX_ik (x_i - x_k).
///   gradient_y (compute_gradient_y), #Y by 3, the same with the roles of X and Y exchanged, from the
///   same solve: the columns of P normalised to b_j = 1/m (the plan of (softmin(g'), g') with
///   g' = softmin(f), exact at convergence), and the Y-Y self problem when debiased.
///   iterations counts annealing stages and target iterations (plus both self problems when debiased);
///   status is max_iterations when the marginal error at the target eps is above tolerance when
///   max_iterations iterations are spent (in any of the solves).
///   solver multiscale (automatic from kSinkhornMultiscaleMinPoints = 4096 points): the same problem and
///   tolerance, but every soft-min runs only over the cell blocks whose log-plan bound
///   f_a + g_b - min C_ab >= -tau eps (tau = 20; the neglected mass of a row is <= e^-tau of it);
///   see sinkhorn_multiscale.hpp.
///   Weights: every 1/n above becomes a_i (1/m: b_j); gradient row i = 2 a_i (x_i - sum_j P_ij y_j / a_i).
///   Points of weight 0 carry no mass: they are left out of the solve (gradient rows 0, potentials NaN)
///   but count for the bounding box that normalises the coordinates and starts the annealing.
/// @throws std::invalid_argument on empty clouds, NaN/Inf, epsilon < 0 or non-finite, blur <= 0 or
///   non-finite (when epsilon is 0), eps below 1e-12 x the squared bounding-box diagonal of X u Y (no
///   longer entropic OT in double precision), scaling_factor outside (0, 1), max_iterations <= 0,
///   tolerance <= 0
/// @note log-domain updates, over-relaxed at the target eps, OpenMP over rows (results independent of
///   the thread count); thread safe. dense: O(n + m) memory (C never stored), O(n m) per iteration.
///   multiscale: O(n + m + kept cell pairs) memory, O(kept entries) per iteration (kernel_fraction
///   of n m; measurements in sinkhorn.cpp).
///   Cuturi, "Sinkhorn distances", NeurIPS 2013; Schmitzer, "Stabilized sparse scaling algorithms
///   for entropy regularized transport problems", SISC 2019; Feydy et al., "Interpolating between
///   optimal transport and MMD using Sinkhorn divergences", AISTATS 2019; Thibault et al.,
///   "Overrelaxed Sinkhorn-Knopp algorithm for regularized optimal transport", Algorithms 2021.
SinkhornResult sinkhorn(const Cloud& x, const Cloud& y, const SinkhornOptions& options = {});

/// The metric_spec.hpp description of this metric (one entry of metric_specs()).
/// sinkhorn: options blur, epsilon (alternatives: giving both is an OptionError), max_iterations,
/// tolerance, debiased, regularized, solver;
/// params with epsilon, iterations, solver_used, marginal_error, transport_value, regularized_value;
/// details f, g (the dual potentials, input order).
MetricSpec sinkhorn_spec();

}  // namespace pcdist::metrics
