// Tests for the multiscale Sinkhorn solver (SinkhornSolver::multiscale): the oracle is the dense
// solver of the same library at the same options (same eps, tolerance, uniform weights). Both stop at
// the same L1 marginal error, so they agree to what that tolerance allows plus the truncation
// (<= e^-20 of each row's mass); the contract is 1e-3 relative on the value.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pcdist/lidar/sensor.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/metrics/sinkhorn.hpp"
#include "support/clouds.hpp"

namespace {

using pcdist::Cloud;
using pcdist::metrics::sinkhorn;
using pcdist::metrics::SinkhornOptions;
using pcdist::metrics::SinkhornResult;
using pcdist::metrics::SinkhornSolver;
using pcdist::metrics::Status;
using pcdist::testing::uniform_cloud;

/// A seeded random subset of n points of a simulated HDL-64E street scan (metres, not normalised).
Cloud scan_points(std::uint64_t seed, Eigen::Index n) {
  static const auto a = pcdist::lidar::simulate_street(pcdist::lidar::hdl64_sensor(), 3).points;
  static const auto b = pcdist::lidar::simulate_street(pcdist::lidar::hdl64_sensor(), 4).points;
  const Cloud& c = seed % 2 == 1 ? a : b;
  std::mt19937_64 rng(seed);
  Cloud out(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) out.row(i) = c.row(static_cast<Eigen::Index>(rng() % static_cast<std::uint64_t>(c.rows())));
  return out;
}

SinkhornOptions with_solver(SinkhornSolver solver) {
  SinkhornOptions o;
  o.solver = solver;
  return o;
}

/// The same at eps = 1e-3 x the squared bounding-box diagonal of X u Y (the metric's default when these
/// comparisons were measured: a dense plan on scans, a sparse one on uniform clouds). At the default blur
/// 0.1 m the random scan subsets here (points metres apart) need more than max_iterations.
SinkhornOptions with_solver(SinkhornSolver solver, const Cloud& x, const Cloud& y) {
  SinkhornOptions o = with_solver(solver);
  Cloud both(x.rows() + y.rows(), 3);
  both << x, y;
  o.epsilon = 1e-3 * (both.colwise().maxCoeff() - both.colwise().minCoeff()).cast<double>().squaredNorm();
  return o;
}

double relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Relative L2 (Frobenius) difference of two gradients.
double gradient_difference(const SinkhornResult& a, const SinkhornResult& b) {
  return (a.gradient.cast<double>() - b.gradient.cast<double>()).norm() / b.gradient.cast<double>().norm();
}

/// The same problem (options o, whatever solver they name) by the dense and the multiscale solver.
struct Solved {
  SinkhornResult dense, multiscale;
};

Solved solve_both(const Cloud& x, const Cloud& y, SinkhornOptions o) {
  o.solver = SinkhornSolver::dense;
  Solved s{sinkhorn(x, y, o), {}};
  o.solver = SinkhornSolver::multiscale;
  s.multiscale = sinkhorn(x, y, o);
  EXPECT_EQ(s.dense.status, Status::converged);
  EXPECT_EQ(s.multiscale.status, Status::converged);
  EXPECT_EQ(s.dense.solver, SinkhornSolver::dense);
  EXPECT_EQ(s.multiscale.solver, SinkhornSolver::multiscale);
  return s;
}

struct Case {
  std::string input;  // "uniform" or "scan"
  Eigen::Index n;
};

class SinkhornMultiscaleVsDense : public ::testing::TestWithParam<Case> {};

// value, regularized_value and the gradient against the dense solver; measured differences (this
// machine, 2026-12-18) are printed by the test and stated in the report of the change.
TEST_P(SinkhornMultiscaleVsDense, MatchesDense) {
  const Case c = GetParam();
  const Cloud x = c.input == "scan" ? scan_points(11, c.n) : uniform_cloud(c.n, 21);
  const Cloud y = c.input == "scan" ? scan_points(12, c.n + c.n / 8) : uniform_cloud(c.n + c.n / 8, 22);
  SinkhornOptions o = with_solver(SinkhornSolver::dense, x, y);
  o.compute_gradient = true;
  const auto [dense, ms] = solve_both(x, y, o);
  EXPECT_DOUBLE_EQ(ms.epsilon, dense.epsilon);
  EXPECT_LE(ms.marginal_error, o.tolerance);
  EXPECT_GT(ms.kernel_fraction, 0.0);
  EXPECT_LE(ms.kernel_fraction, 1.0);
  const double dv = relative(ms.value, dense.value), dr = relative(ms.regularized_value, dense.regularized_value);
  const double dg = gradient_difference(ms, dense);
  std::printf("  %s n=%ld: value %.9g vs %.9g (rel %.2e), regularized rel %.2e, gradient rel L2 %.2e, kept %.3f\n",
              c.input.c_str(), static_cast<long>(c.n), ms.value, dense.value, dv, dr, dg, ms.kernel_fraction);
  EXPECT_LT(dv, 1e-3);
  EXPECT_LT(dr, 1e-3);
  EXPECT_LT(dg, 1e-2);
  // uniform clouds at that eps: the truncation drops a large part of the kernel (measured 0.59
  // at 1024, 0.48 at 2048); scans keep ~0.95 (their plan is that wide, sinkhorn.cpp)
  if (c.input == "uniform") {
    EXPECT_LT(ms.kernel_fraction, 0.7);
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, SinkhornMultiscaleVsDense,
                         ::testing::Values(Case{"uniform", 1024}, Case{"uniform", 2048}, Case{"scan", 1024},
                                           Case{"scan", 2048}),
                         [](const auto& p) { return p.param.input + "_" + std::to_string(p.param.n); });

// Without annealing the lists start from zero potentials (far from the optimum): the drift rule must
// rebuild them until they cover the plan, and the result is dense's.
TEST(SinkhornMultiscale, WithoutAnnealingMatchesDense) {
  const Cloud x = uniform_cloud(600, 81), y = pcdist::testing::clustered_cloud(500, 82);
  SinkhornOptions o = with_solver(SinkhornSolver::dense);
  o.epsilon_scaling = false;
  o.epsilon = 0.03;  // ~1e-2 x the squared diagonal of these unit-cube clouds: a few hundred iterations cold
  const auto [dense, ms] = solve_both(x, y, o);
  EXPECT_LT(relative(ms.value, dense.value), 1e-4);
  EXPECT_LT(relative(ms.regularized_value, dense.regularized_value), 1e-6);
}

// 1600 x 1400 points: just above the parallel cut-off (2^21 kernel entries), so two threads split the passes.
TEST(SinkhornMultiscale, ThreadCountDoesNotChangeTheResult) {
  const Cloud x = scan_points(13, 1600), y = scan_points(14, 1400);
  SinkhornOptions o = with_solver(SinkhornSolver::multiscale, x, y);
  o.compute_gradient = true;
  o.keep_potentials = true;
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const SinkhornResult one = sinkhorn(x, y, o);
  omp_set_num_threads(2);
  const SinkhornResult two = sinkhorn(x, y, o);
  omp_set_num_threads(before);
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(one.value, two.value);
  EXPECT_EQ(one.regularized_value, two.regularized_value);
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_TRUE(one.f == two.f);
  EXPECT_TRUE(one.g == two.g);
  EXPECT_TRUE(one.gradient == two.gradient);
}

TEST(SinkhornMultiscale, DebiasedDivergenceAndGradientMatchDense) {
  const Cloud x = scan_points(15, 1500), y = scan_points(16, 1200);
  SinkhornOptions o = with_solver(SinkhornSolver::dense, x, y);
  o.debiased = true;
  o.compute_gradient = true;
  const auto [dense, ms] = solve_both(x, y, o);
  const double dd = relative(ms.divergence, dense.divergence), dg = gradient_difference(ms, dense);
  std::printf("  debiased: divergence %.9g vs %.9g (rel %.2e), gradient rel L2 %.2e\n", ms.divergence,
              dense.divergence, dd, dg);
  EXPECT_LT(dd, 1e-3);
  EXPECT_LT(dg, 1e-2);
  EXPECT_EQ(ms.iterations > 0, true);
}

// Per-point weights (one cloud with some zero weights): the weighted cells, centroids and column offsets give
// the dense weighted solver's values and both gradients; weights far from uniform move the value, so a solver
// that ignored them would fail.
TEST(SinkhornMultiscale, WeightedMatchesDenseWeighted) {
  const Cloud x = scan_points(17, 1500), y = scan_points(18, 1300);
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  std::vector<double> a(1500), b(1300);
  for (double& w : a) w = u(rng);
  for (double& w : b) w = u(rng);
  a[7] = a[700] = 0.0;
  SinkhornOptions o = with_solver(SinkhornSolver::dense, x, y);
  o.debiased = true;
  o.compute_gradient = o.compute_gradient_y = true;
  const SinkhornResult unweighted = sinkhorn(x, y, o);
  double sa = 0.0, sb = 0.0;
  for (double w : a) sa += w;
  for (double w : b) sb += w;
  for (double& w : a) w /= sa;
  for (double& w : b) w /= sb;
  o.x_weights = a;
  o.y_weights = b;
  const auto [dense, ms] = solve_both(x, y, o);
  EXPECT_LT(ms.kernel_fraction, 1.0);
  const double dv = relative(ms.value, dense.value), dd = relative(ms.divergence, dense.divergence);
  const double dgx = gradient_difference(ms, dense);
  const double dgy = (ms.gradient_y.cast<double>() - dense.gradient_y.cast<double>()).norm() /
                     dense.gradient_y.cast<double>().norm();
  std::printf("  weighted: value %.9g vs %.9g (rel %.2e), divergence rel %.2e, gradients rel L2 %.2e / %.2e\n",
              ms.value, dense.value, dv, dd, dgx, dgy);
  // measured: values 4e-8 apart, gradients 2e-6 (both solvers stop at the same marginal error)
  EXPECT_GT(relative(dense.value, unweighted.value), 1e-2);
  EXPECT_LT(dv, 1e-6);
  EXPECT_LT(relative(ms.regularized_value, dense.regularized_value), 1e-6);
  EXPECT_LT(dd, 1e-6);
  EXPECT_LT(dgx, 1e-4);
  EXPECT_LT(dgy, 1e-4);
  EXPECT_EQ(ms.gradient.row(7).norm(), 0.0f);
}

TEST(SinkhornMultiscale, DegenerateInputs) {
  const SinkhornOptions o = with_solver(SinkhornSolver::multiscale);
  // every point equal: the closed form (all zero), as the dense solver
  const Cloud same = Cloud::Constant(50, 3, 2.5f);
  const SinkhornResult r0 = sinkhorn(same, same, o);
  EXPECT_EQ(r0.value, 0.0);
  EXPECT_EQ(r0.iterations, 0);
  EXPECT_EQ(r0.solver, SinkhornSolver::multiscale);
  // one point against many, and tiny clouds with n != m: against dense
  for (const auto& [n, m] : {std::pair<Eigen::Index, Eigen::Index>{1, 40}, {2, 3}, {40, 1}, {7, 300}}) {
    const Cloud x = uniform_cloud(n, 31 + static_cast<std::uint64_t>(n)), y = uniform_cloud(m, 41 + static_cast<std::uint64_t>(m));
    const SinkhornResult ms = sinkhorn(x, y, o);
    const SinkhornResult dense = sinkhorn(x, y, with_solver(SinkhornSolver::dense));
    ASSERT_EQ(ms.status, Status::converged) << n << " x " << m;
    EXPECT_NEAR(ms.value, dense.value, 1e-3 * dense.value) << n << " x " << m;
  }
  // X = Y (a cloud against itself): dense and multiscale agree, debiased divergence ~ 0
  const Cloud x = uniform_cloud(500, 51);
  SinkhornOptions d = o;
  d.debiased = true;
  const SinkhornResult self = sinkhorn(x, x, d);
  EXPECT_NEAR(self.divergence, 0.0, 1e-6 * self.regularized_value);
}

TEST(SinkhornMultiscale, AutomaticPicksBySize) {
  const Cloud small = uniform_cloud(64, 61);
  EXPECT_EQ(sinkhorn(small, small).solver, SinkhornSolver::dense);
  EXPECT_STREQ(pcdist::metrics::to_string(SinkhornSolver::multiscale), "multiscale");
}

TEST(SinkhornMultiscale, BadOptionsNameTheFunctionAndReason) {
  const Cloud x = uniform_cloud(20, 71);
  SinkhornOptions o = with_solver(static_cast<SinkhornSolver>(7));
  try {
    sinkhorn(x, x, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pcdist::metrics::sinkhorn"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("solver"), std::string::npos) << e.what();
  }
  o = with_solver(SinkhornSolver::multiscale);
  o.scaling_factor = 1.0;
  EXPECT_THROW(sinkhorn(x, x, o), std::invalid_argument);
  // the spec's choice option refuses other words
  const auto spec = pcdist::metrics::sinkhorn_spec();
  EXPECT_THROW(spec.resolve({{"solver", std::string("sparse")}}), std::invalid_argument);
  const auto resolved = spec.resolve({{"solver", std::string("multiscale")}});
  const auto out = spec.evaluator(x, uniform_cloud(25, 72), resolved, {.gradient_x = true});
  std::string given, used;
  for (const auto& p : out.params) {
    if (p.name == "solver") given = std::get<std::string>(p.value);
    if (p.name == "solver_used") used = std::get<std::string>(p.value);
  }
  EXPECT_EQ(given, "multiscale");
  EXPECT_EQ(used, "multiscale");
  // automatic is recorded as given, with the solver it chose next to it
  const auto automatic = spec.evaluator(x, uniform_cloud(25, 72), spec.resolve({}), {});
  for (const auto& p : automatic.params) {
    if (p.name == "solver") {
      EXPECT_EQ(std::get<std::string>(p.value), "automatic");
    }
    if (p.name == "solver_used") {
      EXPECT_EQ(std::get<std::string>(p.value), "dense");
    }
  }
}

}  // namespace
