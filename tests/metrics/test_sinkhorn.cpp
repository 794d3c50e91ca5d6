// Tests for pcdist::metrics::sinkhorn against independent oracles: a dense O(n m) log-domain
// Sinkhorn in double written here, brute-force exact OT over permutations, closed forms
// (n = 1, coincident points), finite differences, and invariances of the definition.

// GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "pcdist/metrics/sinkhorn.hpp"
#include "pcdist/metrics/emd_exact.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/clouds.hpp"

namespace {

using pcdist::Cloud;
using pcdist::metrics::emd_exact;
using pcdist::metrics::EmdExactOptions;
using pcdist::metrics::GroundCost;
using pcdist::metrics::sinkhorn;
using pcdist::metrics::SinkhornSolver;
using pcdist::metrics::SinkhornOptions;
using pcdist::metrics::SinkhornResult;
using pcdist::metrics::Status;
using pcdist::testing::clustered_cloud;
using pcdist::testing::uniform_cloud;

double sq_dist(const Cloud& x, Eigen::Index i, const Cloud& y, Eigen::Index j) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(x(i, k)) - static_cast<double>(y(j, k));
    s += d * d;
  }
  return s;
}

// ---- Dense reference: plain log-domain Sinkhorn in double, O(n m) memory, no tricks. ----
struct Dense {
  Eigen::MatrixXd plan;
  Eigen::VectorXd f, g;
  double value = 0.0, regularized = 0.0;
};

Dense dense_sinkhorn(const Cloud& x, const Cloud& y, double eps, int iterations) {
  const Eigen::Index n = x.rows(), m = y.rows();
  Eigen::MatrixXd c(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) c(i, j) = sq_dist(x, i, y, j);
  const double log_a = -std::log(static_cast<double>(n)), log_b = -std::log(static_cast<double>(m));
  Dense d;
  d.f = Eigen::VectorXd::Zero(n);
  d.g = Eigen::VectorXd::Zero(m);
  auto lse = [](const Eigen::VectorXd& v) {
    const double mx = v.maxCoeff();
    return mx + std::log((v.array() - mx).exp().sum());
  };
  for (int it = 0; it < iterations; ++it) {
    for (Eigen::Index j = 0; j < m; ++j)
      d.g(j) = -eps * lse((d.f - c.col(j)).array() / eps + log_a);
    for (Eigen::Index i = 0; i < n; ++i)
      d.f(i) = -eps * lse((d.g - c.row(i).transpose()).array() / eps + log_b);
  }
  d.plan.resize(n, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) d.plan(i, j) = std::exp(log_a + log_b + (d.f(i) + d.g(j) - c(i, j)) / eps);
  d.value = (d.plan.array() * c.array()).sum();
  d.regularized = d.f.mean() + d.g.mean();
  return d;
}

SinkhornOptions tight(double eps) {
  SinkhornOptions o;
  o.epsilon = eps;
  o.tolerance = 1e-9;
  o.max_iterations = 50000;
  return o;
}

// The dense reference at absolute eps; float (eps' >= 1e-3) and double (eps' < 1e-3) kernels.
class SinkhornDense : public ::testing::TestWithParam<double> {};

TEST_P(SinkhornDense, MatchesDenseReference) {
  const double eps = GetParam();
  const Cloud x = uniform_cloud(60, 11), y = clustered_cloud(45, 12);
  SinkhornOptions o = tight(eps);
  o.keep_potentials = true;
  const SinkhornResult r = sinkhorn(x, y, o);
  ASSERT_EQ(r.status, Status::converged);
  EXPECT_LE(r.marginal_error, o.tolerance);
  EXPECT_DOUBLE_EQ(r.epsilon, eps);
  const Dense d = dense_sinkhorn(x, y, eps, 20000);

  EXPECT_NEAR(r.value, d.value, 2e-6 * d.value);
  EXPECT_NEAR(r.regularized_value, d.regularized, 2e-6 * std::abs(d.regularized) + 1e-9);

  // Potentials up to the constant (f + c, g - c).
  const double shift = (r.f - d.f).mean();
  EXPECT_NEAR((r.g - d.g).mean(), -shift, 1e-6);
  EXPECT_LT((r.f.array() - d.f.array() - shift).abs().maxCoeff(), 1e-6);
  EXPECT_LT((r.g.array() - d.g.array() + shift).abs().maxCoeff(), 1e-6);

  // The plan of the returned potentials: rows exact, columns within the tolerance (L1).
  Eigen::MatrixXd plan(x.rows(), y.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (Eigen::Index j = 0; j < y.rows(); ++j)
      plan(i, j) = std::exp((r.f(i) + r.g(j) - sq_dist(x, i, y, j)) / eps) / static_cast<double>(x.rows() * y.rows());
  const Eigen::VectorXd rows = plan.rowwise().sum(), cols = plan.colwise().sum().transpose();
  EXPECT_LT((rows.array() * static_cast<double>(x.rows()) - 1.0).abs().maxCoeff(), 1e-5);
  EXPECT_LT((cols.array() - 1.0 / static_cast<double>(y.rows())).abs().sum(), 1e-6);
  EXPECT_LT((plan - d.plan).cwiseAbs().sum(), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Eps, SinkhornDense, ::testing::Values(0.05, 0.01, 0.002));

// The float kernel (eps' >= 1e-3 and tolerance >= 1e-7) streams every row in one pass from the
// second target iteration on, bounded by the previous iteration's result; it must agree with the
// dense double reference to what its tolerance allows.
TEST(Sinkhorn, FloatKernelMatchesDenseReference) {
  const Cloud x = uniform_cloud(160, 13), y = clustered_cloud(130, 14);
  SinkhornOptions o;
  o.epsilon = 0.01;  // eps' = eps / diag^2 >= 0.01 / 3: the float kernel
  o.tolerance = 1e-6;
  const SinkhornResult r = sinkhorn(x, y, o);
  ASSERT_EQ(r.status, Status::converged);
  const Dense d = dense_sinkhorn(x, y, o.epsilon, 4000);
  EXPECT_NEAR(r.value, d.value, 2e-5 * d.value);
  EXPECT_NEAR(r.regularized_value, d.regularized, 2e-5 * std::abs(d.regularized));
}

// Without annealing the potentials first move by many eps per iteration: the one-pass bound is too
// loose there and rows fall back to the two-pass kernel, then switch to one pass near convergence.
// Clouds 3 units apart make the exponents large; both kernels (float, double) must land on the reference.
TEST(Sinkhorn, WithoutAnnealingLargeUpdatesStillConverge) {
  const Cloud x = uniform_cloud(70, 15);
  Cloud y = clustered_cloud(50, 16);
  y.col(0).array() += 3.0f;
  for (const double tolerance : {1e-6, 1e-9}) {
    SinkhornOptions o;
    o.epsilon = 0.05;
    o.tolerance = tolerance;
    o.epsilon_scaling = false;
    o.max_iterations = 50000;
    const SinkhornResult r = sinkhorn(x, y, o);
    ASSERT_EQ(r.status, Status::converged) << tolerance;
    const Dense d = dense_sinkhorn(x, y, o.epsilon, 20000);
    EXPECT_NEAR(r.value, d.value, 2e-5 * d.value) << tolerance;
    EXPECT_NEAR(r.regularized_value, d.regularized, 2e-5 * std::abs(d.regularized)) << tolerance;
  }
}

// ---- Small eps approaches exact OT (brute force over permutations), within eps log n. ----
TEST(Sinkhorn, ApproachesExactOtAsEpsShrinks) {
  const Eigen::Index n = 6;
  const Cloud x = uniform_cloud(n, 21), y = uniform_cloud(n, 22);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  double exact = std::numeric_limits<double>::infinity();
  do {
    double c = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) c += sq_dist(x, i, y, perm[i]);
    exact = std::min(exact, c / static_cast<double>(n));
  } while (std::next_permutation(perm.begin(), perm.end()));

  double previous_gap = std::numeric_limits<double>::infinity();
  // (Smaller eps: Sinkhorn's rate ~ 1 - exp(-cost gap / eps) makes 6 points take > 1e6 iterations.)
  for (double eps : {1e-1, 3e-2, 1e-2, 5e-3}) {
    SinkhornOptions o = tight(eps);
    o.max_iterations = 200000;
    const SinkhornResult r = sinkhorn(x, y, o);
    ASSERT_EQ(r.status, Status::converged) << eps;
    // <P_eps, C> >= OT (P_eps is a coupling) and <P_eps, C> <= OT_eps <= OT + eps KL(P* | ab^T) = OT + eps log n.
    const double bound = eps * std::log(static_cast<double>(n));
    const double gap = r.value - exact;
    EXPECT_GE(gap, -1e-7) << eps;
    EXPECT_LE(gap, bound + 1e-7) << eps;
    EXPECT_GE(r.regularized_value, r.value - 1e-7) << eps;
    EXPECT_LE(r.regularized_value - exact, bound + 1e-7) << eps;
    EXPECT_LE(gap, previous_gap + 1e-9) << eps;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 5e-3 * std::log(6.0));
}

// ---- Closed forms. ----
TEST(Sinkhorn, SinglePointSourceIsMeanSquaredDistance) {
  const Cloud x = uniform_cloud(1, 31), y = uniform_cloud(10, 32);
  SinkhornOptions o = tight(0.01);
  o.compute_gradient = true;
  const SinkhornResult r = sinkhorn(x, y, o);
  double mean = 0.0;
  Eigen::Vector3d grad = Eigen::Vector3d::Zero();
  for (Eigen::Index j = 0; j < y.rows(); ++j) {
    mean += sq_dist(x, 0, y, j) / 10.0;
    for (int k = 0; k < 3; ++k) grad(k) += 2.0 * (x(0, k) - y(j, k)) / 10.0;
  }
  EXPECT_EQ(r.status, Status::converged);
  EXPECT_NEAR(r.value, mean, 1e-6 * mean);
  // One coupling only: KL(P | a b^T) = 0, so the entropic objective is the cost itself.
  EXPECT_NEAR(r.regularized_value, mean, 1e-6 * mean);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.gradient(0, k), grad(k), 1e-5);
}

TEST(Sinkhorn, AllPointsIdenticalIsZero) {
  Cloud x(5, 3), y(3, 3);
  x.rowwise() = Eigen::RowVector3f(1.5f, -2.0f, 0.25f);
  y.rowwise() = Eigen::RowVector3f(1.5f, -2.0f, 0.25f);
  SinkhornOptions o;
  o.compute_gradient = true;
  o.debiased = true;
  o.keep_potentials = true;
  const SinkhornResult r = sinkhorn(x, y, o);
  EXPECT_EQ(r.status, Status::converged);
  EXPECT_EQ(r.value, 0.0);
  EXPECT_EQ(r.regularized_value, 0.0);
  EXPECT_EQ(r.divergence, 0.0);
  EXPECT_EQ(r.epsilon, 2.0 * 0.1 * 0.1);  // the eps asked for (default blur 0.1)
  ASSERT_EQ(r.gradient.rows(), 5);
  EXPECT_EQ(r.gradient.cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ(r.f.size(), 5);
  EXPECT_EQ(r.g.size(), 3);
}

TEST(Sinkhorn, SmallBlurOnSparseCloudsConvergesThroughConvergedStages) {
  // 400 points in a 20 m x 20 m x 2 m box against 400 others: about 1.3 m apart, 13 blurs at the default 0.1 m, the
  // regime of lidar scans far from the sensor, where the plan is nearly an assignment. Every annealing stage runs to a
  // marginal error of 1e-3 before eps shrinks; with one iteration per stage the target solve here does not converge
  // within the default budget. Oracle: the exact optimal assignment (squared cost), OT <= <P_eps, C> <= OT + eps log n.
  const Eigen::Index n = 400;
  Cloud x = uniform_cloud(n, 71), y = uniform_cloud(n, 72);
  const Eigen::RowVector3f box(20.0f, 20.0f, 2.0f);
  x = x.array().rowwise() * box.array();
  y = y.array().rowwise() * box.array();
  EmdExactOptions exact_options;
  exact_options.cost = GroundCost::squared_euclidean;
  const double exact = emd_exact(x, y, exact_options).value;
  SinkhornOptions o;  // the defaults: blur 0.1 (eps 0.02), tolerance 1e-5, 10000 iterations in all
  o.solver = SinkhornSolver::dense;
  const SinkhornResult r = sinkhorn(x, y, o);
  ASSERT_EQ(r.status, Status::converged) << r.iterations << " iterations, marginal error " << r.marginal_error;
  EXPECT_LE(r.marginal_error, o.tolerance);
  const double eps = 0.02;
  EXPECT_GE(r.value - exact, -1e-6 * exact) << "a coupling cannot beat the optimal assignment";
  EXPECT_LE(r.value - exact, eps * std::log(static_cast<double>(n)) + 1e-6 * exact);
  EXPECT_EQ(r.kept_entries, n * n);
  EXPECT_EQ(r.truncated_mass_bound, 0.0);
  o.solver = SinkhornSolver::multiscale;
  const SinkhornResult ms = sinkhorn(x, y, o);
  ASSERT_EQ(ms.status, Status::converged) << ms.iterations << " iterations, marginal error " << ms.marginal_error;
  EXPECT_NEAR(ms.value, r.value, 1e-4 * r.value) << "the same problem to the same tolerance";
  EXPECT_LT(ms.kept_entries, n * n);
  EXPECT_NEAR(static_cast<double>(ms.kept_entries), ms.kernel_fraction * static_cast<double>(n * n), 0.5);
  EXPECT_DOUBLE_EQ(ms.truncated_mass_bound, std::exp(-20.0));
}

// ---- Properties of the definition. ----
TEST(Sinkhorn, DebiasedDivergenceIsZeroOnItselfAndNonNegative) {
  SinkhornOptions o = tight(0.01);
  o.debiased = true;
  const Cloud x = clustered_cloud(80, 41);
  const SinkhornResult same = sinkhorn(x, x, o);
  EXPECT_NEAR(same.divergence, 0.0, 1e-8) << to_string(same.status) << " it " << same.iterations << " err " << same.marginal_error << " value " << same.regularized_value;
  EXPECT_GT(same.value, 0.0);  // the biased value is not 0
  o.tolerance = 1e-8;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const Cloud a = uniform_cloud(60, 100 + seed), b = clustered_cloud(50, 200 + seed);
    const SinkhornResult r = sinkhorn(a, b, o);
    EXPECT_EQ(r.status, Status::converged);
    EXPECT_GT(r.divergence, 0.0) << seed;
    EXPECT_LT(r.divergence, r.regularized_value) << seed;
    // a small perturbation gives a small divergence
    const SinkhornResult near = sinkhorn(a, pcdist::testing::jittered(a, 0.01f, seed), o);
    EXPECT_GE(near.divergence, 0.0) << seed;
    EXPECT_LT(near.divergence, 0.1 * r.divergence) << seed;
  }
}

TEST(Sinkhorn, SymmetricInXAndY) {
  const Cloud x = uniform_cloud(70, 51), y = clustered_cloud(40, 52);
  const SinkhornResult xy = sinkhorn(x, y, tight(0.01)), yx = sinkhorn(y, x, tight(0.01));
  EXPECT_NEAR(xy.value, yx.value, 1e-6 * xy.value);
  EXPECT_NEAR(xy.regularized_value, yx.regularized_value, 1e-6 * xy.regularized_value);
}

TEST(Sinkhorn, TranslationInvariant) {
  const Cloud x = uniform_cloud(70, 61), y = clustered_cloud(40, 62);
  Cloud xs = x, ys = y;
  const Eigen::RowVector3f shift(10.0f, -5.0f, 3.0f);
  xs.rowwise() += shift;
  ys.rowwise() += shift;
  SinkhornOptions o = tight(0.01);
  o.debiased = true;
  const SinkhornResult a = sinkhorn(x, y, o), b = sinkhorn(xs, ys, o);
  EXPECT_NEAR(a.value, b.value, 1e-5 * a.value);
  EXPECT_NEAR(a.divergence, b.divergence, 1e-5 * a.divergence);
}

TEST(Sinkhorn, ScalesQuadratically) {
  const Cloud x = uniform_cloud(70, 71), y = clustered_cloud(40, 72);
  const float s = 7.0f;
  const Cloud xs = s * x, ys = s * y;
  const SinkhornResult a = sinkhorn(x, y, tight(0.01));
  const SinkhornResult b = sinkhorn(xs, ys, tight(0.01 * s * s));
  EXPECT_NEAR(b.value, s * s * a.value, 1e-5 * b.value);
  EXPECT_NEAR(b.regularized_value, s * s * a.regularized_value, 1e-5 * b.regularized_value);

}

// ---- The regulariser: blur sigma (a length), eps = 2 sigma^2. ----
SinkhornOptions tight_blur(double blur) {
  SinkhornOptions o = tight(1.0);
  o.epsilon = 0.0;
  o.blur = blur;
  return o;
}

TEST(SinkhornBlur, BlurIsEpsilonTwiceItsSquare) {
  const Cloud x = uniform_cloud(60, 121), y = clustered_cloud(45, 122);
  for (const double b : {0.05, 0.1, 0.3}) {
    SinkhornOptions by_blur = tight_blur(b), by_eps = tight(2.0 * b * b);
    by_blur.debiased = by_eps.debiased = true;
    by_blur.compute_gradient = by_eps.compute_gradient = true;
    const SinkhornResult rb = sinkhorn(x, y, by_blur), re = sinkhorn(x, y, by_eps);
    EXPECT_EQ(rb.epsilon, 2.0 * b * b) << b;
    EXPECT_EQ(rb.value, re.value) << b;  // the same eps: bit-identical
    EXPECT_EQ(rb.regularized_value, re.regularized_value) << b;
    EXPECT_EQ(rb.divergence, re.divergence) << b;
    EXPECT_EQ(rb.iterations, re.iterations) << b;
    EXPECT_EQ((rb.gradient - re.gradient).cwiseAbs().maxCoeff(), 0.0f) << b;
    // and the independent dense reference at eps = 2 b^2
    const Dense d = dense_sinkhorn(x, y, 2.0 * b * b, 20000);
    EXPECT_NEAR(rb.value, d.value, 1e-7 * d.value) << b;
  }
}

TEST(SinkhornBlur, DefaultIsBlurOneTenth) {
  const Cloud x = uniform_cloud(50, 123), y = uniform_cloud(40, 124);
  EXPECT_EQ(SinkhornOptions{}.blur, 0.1);
  EXPECT_EQ(SinkhornOptions{}.epsilon, 0.0);
  const SinkhornResult by_default = sinkhorn(x, y);
  SinkhornOptions explicit_eps;
  explicit_eps.epsilon = 0.02;
  const SinkhornResult at_002 = sinkhorn(x, y, explicit_eps);
  EXPECT_EQ(by_default.status, Status::converged);
  EXPECT_NEAR(by_default.epsilon, 0.02, 1e-17);  // 2 x 0.1^2 in double: 0.02 to the last bit or one off
  // eps equal to the last bit or one ulp apart: the same problem, stopped at the same tolerance
  EXPECT_NEAR(by_default.value, at_002.value, 1e-9 * at_002.value);
  EXPECT_NEAR(by_default.regularized_value, at_002.regularized_value, 1e-9 * std::abs(at_002.regularized_value));
  // and it is not the bounding box's: the same cloud scaled x10 keeps eps = 0.02
  const Cloud xs = 10.0f * x, ys = 10.0f * y;
  SinkhornOptions loose;
  loose.max_iterations = 1;  // only eps is looked at here
  EXPECT_EQ(sinkhorn(xs, ys, loose).epsilon, by_default.epsilon);
}

// Metres and decimetres: the same clouds x10 with the blur x10 give 100x every value (squared units).
TEST(SinkhornBlur, ScalingTheCloudAndTheBlurScalesTheValueBySquare) {
  const Cloud x = uniform_cloud(64, 125), y = clustered_cloud(48, 126);
  const Cloud xs = 10.0f * x, ys = 10.0f * y;
  SinkhornOptions o = tight_blur(0.1), os = tight_blur(1.0);
  o.debiased = os.debiased = true;
  const SinkhornResult a = sinkhorn(x, y, o), b = sinkhorn(xs, ys, os);
  ASSERT_EQ(a.status, Status::converged);
  ASSERT_EQ(b.status, Status::converged);
  EXPECT_NEAR(b.epsilon, 100.0 * a.epsilon, 1e-12 * b.epsilon);
  EXPECT_NEAR(b.value, 100.0 * a.value, 1e-6 * b.value);
  EXPECT_NEAR(b.regularized_value, 100.0 * a.regularized_value, 1e-6 * std::abs(b.regularized_value));
  EXPECT_NEAR(b.divergence, 100.0 * a.divergence, 1e-6 * b.divergence);
}

TEST(Sinkhorn, ThreadCountDoesNotChangeTheResult) {
  const Cloud x = uniform_cloud(1500, 81), y = uniform_cloud(1411, 82);  // above the parallel cut-off (2^21 pairs)
  SinkhornOptions o;
  o.epsilon = 0.05;
  o.compute_gradient = true;
  o.debiased = true;
  omp_set_num_threads(1);
  const SinkhornResult one = sinkhorn(x, y, o);
  omp_set_num_threads(2);
  const SinkhornResult many = sinkhorn(x, y, o);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(many.threads, 2);  // the parallel path was taken
  EXPECT_EQ(one.value, many.value);
  EXPECT_EQ(one.divergence, many.divergence);
  EXPECT_EQ(one.iterations, many.iterations);
  EXPECT_EQ((one.gradient - many.gradient).cwiseAbs().maxCoeff(), 0.0f);
}

// ---- Status. ----
TEST(Sinkhorn, IterationBudgetIsAStatusNotAnException) {
  const Cloud x = uniform_cloud(100, 91), y = clustered_cloud(100, 92);
  SinkhornOptions o;
  o.epsilon = 0.001;
  o.max_iterations = 1;
  o.tolerance = 1e-12;
  o.epsilon_scaling = false;
  SinkhornResult r;
  ASSERT_NO_THROW(r = sinkhorn(x, y, o));
  EXPECT_EQ(r.status, Status::max_iterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT(r.marginal_error, o.tolerance);
  EXPECT_TRUE(std::isfinite(r.value));

  o.epsilon_scaling = true;
  r = sinkhorn(x, y, o);
  EXPECT_EQ(r.status, Status::max_iterations);
  EXPECT_GT(r.iterations, 1);  // annealing stages count too

  const SinkhornResult ok = sinkhorn(x, uniform_cloud(80, 93), SinkhornOptions{});
  EXPECT_EQ(ok.status, Status::converged);
  EXPECT_LE(ok.marginal_error, SinkhornOptions{}.tolerance);
}

// The budget runs out while the over-relaxed iteration is still relaxing (k > the 12-step rate probe,
// far from the tolerance): the returned potentials must still give exact row marginals (f = softmin(g)).
TEST(Sinkhorn, BudgetExhaustedWhileRelaxedKeepsRowsExact) {
  const Cloud x = uniform_cloud(80, 94), y = clustered_cloud(70, 95);
  for (const double tolerance : {1e-6, 1e-12}) {  // float and double kernels
    SinkhornOptions o;
    o.epsilon = 0.01;  // eps' > 1e-3: float kernel at tolerance 1e-6, double at 1e-12
    o.tolerance = tolerance;
    o.max_iterations = 20;
    o.epsilon_scaling = false;
    o.keep_potentials = true;
    const SinkhornResult r = sinkhorn(x, y, o);
    ASSERT_EQ(r.status, Status::max_iterations) << tolerance;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      double row = 0.0;
      for (Eigen::Index j = 0; j < y.rows(); ++j) row += std::exp((r.f(i) + r.g(j) - sq_dist(x, i, y, j)) / o.epsilon);
      worst = std::max(worst, std::abs(row / static_cast<double>(y.rows()) - 1.0));  // n * sum_j P_ij
    }
    EXPECT_LT(worst, tolerance < 1e-7 ? 1e-10 : 1e-4) << tolerance;  // float: exponents rounded to ~1e-5
  }
}

// ---- Gradients vs central finite differences. ----
TEST(Sinkhorn, GradientOfRegularizedValueMatchesFiniteDifferences) {
  const Cloud x = uniform_cloud(12, 101), y = clustered_cloud(9, 102);
  SinkhornOptions o = tight(0.05);
  o.compute_gradient = true;
  const SinkhornResult r = sinkhorn(x, y, o);
  const Eigen::MatrixXd fd = pcdist::testing::finite_difference_gradient(
      [&](const Cloud& p) { return sinkhorn(p, y, tight(0.05)).regularized_value; }, x, 1e-3f);
  const Eigen::MatrixXd g = r.gradient.cast<double>();
  EXPECT_LT((g - fd).cwiseAbs().maxCoeff(), 1e-4 * g.cwiseAbs().maxCoeff() + 1e-6) << g << "\n\n" << fd;
}

TEST(Sinkhorn, GradientOfDivergenceMatchesFiniteDifferences) {
  const Cloud x = clustered_cloud(11, 111), y = uniform_cloud(8, 112);
  SinkhornOptions o = tight(0.02);
  o.debiased = true;
  o.compute_gradient = true;
  const SinkhornResult r = sinkhorn(x, y, o);
  SinkhornOptions plain = o;
  plain.compute_gradient = false;
  const Eigen::MatrixXd fd = pcdist::testing::finite_difference_gradient(
      [&](const Cloud& p) { return sinkhorn(p, y, plain).divergence; }, x, 1e-3f);
  const Eigen::MatrixXd g = r.gradient.cast<double>();
  EXPECT_LT((g - fd).cwiseAbs().maxCoeff(), 1e-4 * g.cwiseAbs().maxCoeff() + 1e-6) << g << "\n\n" << fd;
}

// ---- Error paths. ----
void expect_invalid(const Cloud& x, const Cloud& y, const SinkhornOptions& o, const std::string& reason) {
  try {
    (void)sinkhorn(x, y, o);
    ADD_FAILURE() << "no exception for " << reason;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pcdist::metrics::sinkhorn"), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

TEST(Sinkhorn, RejectsBadInputAndOptions) {
  const Cloud x = uniform_cloud(5, 1), y = uniform_cloud(4, 2);
  Cloud bad = x;
  bad(2, 1) = std::numeric_limits<float>::quiet_NaN();
  expect_invalid(Cloud(0, 3), y, {}, "cloud X is empty");
  expect_invalid(x, Cloud(0, 3), {}, "cloud Y is empty");
  expect_invalid(bad, y, {}, "non-finite");
  bad(2, 1) = std::numeric_limits<float>::infinity();
  expect_invalid(x, bad, {}, "cloud Y has a non-finite");

  auto with = [](auto set) {
    SinkhornOptions o;
    set(o);
    return o;
  };
  expect_invalid(x, y, with([](auto& o) { o.epsilon = -1.0; }), "epsilon");
  expect_invalid(x, y, with([](auto& o) { o.epsilon = std::nan(""); }), "epsilon must be finite");
  expect_invalid(x, y, with([](auto& o) { o.epsilon = HUGE_VAL; }), "epsilon must be finite");
  expect_invalid(x, y, with([](auto& o) { o.blur = 0.0; }), "blur must be finite and > 0, got 0");
  expect_invalid(x, y, with([](auto& o) { o.blur = -0.1; }), "blur must be finite and > 0");
  expect_invalid(x, y, with([](auto& o) { o.blur = std::nan(""); }), "blur must be finite and > 0");
  expect_invalid(x, y, with([](auto& o) { o.blur = HUGE_VAL; }), "blur must be finite and > 0");
  expect_invalid(x, y, with([](auto& o) { o.blur = 1e-300; }), "not a positive finite number");  // blur^2 underflows
  expect_invalid(x, y, with([](auto& o) { o.blur = 1e200; }), "not a positive finite number");   // ... overflows
  // epsilon > 0 wins over blur, whatever blur holds
  EXPECT_EQ(sinkhorn(x, y, with([](auto& o) { o.blur = -1.0; o.epsilon = 0.05; })).epsilon, 0.05);
  expect_invalid(x, y, with([](auto& o) { o.scaling_factor = 0.0; }), "scaling_factor must lie in (0, 1)");
  expect_invalid(x, y, with([](auto& o) { o.scaling_factor = 1.0; }), "scaling_factor");
  expect_invalid(x, y, with([](auto& o) { o.scaling_factor = std::nan(""); }), "scaling_factor");
  expect_invalid(x, y, with([](auto& o) { o.max_iterations = 0; }), "max_iterations must be > 0");
  expect_invalid(x, y, with([](auto& o) { o.max_iterations = -3; }), "max_iterations");
  expect_invalid(x, y, with([](auto& o) { o.tolerance = 0.0; }), "tolerance");
  expect_invalid(x, y, with([](auto& o) { o.tolerance = -1.0; }), "tolerance must be finite and > 0");
  // eps far below the cloud's scale: refused (the vectorised 2^x and the iteration count both break down)
  expect_invalid(x, y, with([](auto& o) { o.epsilon = 1e-15; }), "below 1e-12");
  expect_invalid(x, y, with([](auto& o) { o.blur = 1e-7; }), "use emd or emd_exact");
}

}  // namespace
