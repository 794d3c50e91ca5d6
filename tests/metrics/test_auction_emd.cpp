// auction_emd against emd_exact (itself tested against brute force and a Hungarian solver):
// bijection, the guaranteed ordering exact <= auction <= exact + gap_bound, accuracy at defaults,
// degenerate clouds, the bid budget, properties, gradient and error paths.
#include "pcdist/metrics/auction_emd.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "pcdist/metrics/emd_exact.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "support/assignment.hpp"
#include "support/clouds.hpp"
#include "support/expect_throws.hpp"

namespace {

using pcdist::Cloud;
using pcdist::metrics::auction_emd;
using pcdist::metrics::AuctionEmdOptions;
using pcdist::metrics::emd_exact;
using pcdist::metrics::EmdExactOptions;
using pcdist::metrics::GroundCost;
using pcdist::metrics::Status;
namespace t = pcdist::testing;

using pcdist::testing::is_permutation;

double mean_cost(const Cloud& x, const Cloud& y, const std::vector<std::int32_t>& phi, GroundCost cost) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double d2 = (x.row(i).cast<double>() - y.row(phi[static_cast<std::size_t>(i)]).cast<double>()).squaredNorm();
    sum += cost == GroundCost::euclidean ? std::sqrt(d2) : d2;
  }
  return sum / static_cast<double>(x.rows());
}

/// exact <= value and value - gap_bound <= exact, with double-rounding slack only.
void expect_bracketed(const pcdist::metrics::AuctionEmdResult& a, double exact, const std::string& what) {
  const double slack = 1e-12 * (1.0 + exact);
  EXPECT_LE(exact, a.value + slack) << what;
  EXPECT_LE(a.value - a.gap_bound, exact + slack) << what;
  EXPECT_GE(a.gap_bound, 0.0) << what;
}

Cloud make_cloud(int kind, Eigen::Index n, std::uint64_t seed) {
  switch (kind) {
    case 0: return t::uniform_cloud(n, seed);
    case 1: return t::clustered_cloud(n, seed);
    default: return t::scanline_cloud(n, seed);
  }
}

// Uniform, clustered and scan-line clouds, n from 1 to 1000, several seeds, both costs: the assignment
// is a permutation, value is its mean cost, exact <= value <= exact + gap_bound, and at defaults the
// bound meets the requested relative gap (status converged).
TEST(AuctionEmd, BracketsTheExactValue) {
  std::uint64_t seed = 1;
  for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
    for (const Eigen::Index n : {1, 2, 3, 17, 100, 333, 1000}) {
      for (int kind = 0; kind < 3; ++kind) {
        if (cost == GroundCost::squared_euclidean && n == 1000 && kind != 2) continue;  // keep it fast
        const Cloud x = make_cloud(kind, n, seed);
        const Cloud y = make_cloud(kind, n, seed + 1000);
        ++seed;
        AuctionEmdOptions o;
        o.cost = cost;
        o.keep_assignment = true;
        const auto a = auction_emd(x, y, o);
        const std::string what = "n=" + std::to_string(n) + " kind=" + std::to_string(kind) +
                                 " cost=" + std::to_string(static_cast<int>(cost));
        ASSERT_TRUE(is_permutation(a.assignment, n)) << what;
        EXPECT_NEAR(mean_cost(x, y, a.assignment, cost), a.value, 1e-12 * (1.0 + a.value)) << what;
        EmdExactOptions eo;
        eo.cost = cost;
        expect_bracketed(a, emd_exact(x, y, eo).value, what);
        EXPECT_EQ(a.status, Status::converged) << what;
        EXPECT_LE(a.gap_bound, 1e-3 * a.value) << what;
        EXPECT_GE(a.iterations, n > 1 ? 1 : 0) << what;
      }
    }
  }
}

// Asynchronous bidding (bidders = 2): whichever bids win, the phase ends eps-happy, so the result is a
// bijection bracketing the exact value within the same guarantee, in float and (through the precision
// stage of a tight gap) double prices, with and without the kd-tree layout (from 512 points).
TEST(AuctionEmd, AsyncBiddersBracketTheExactValue) {
  omp_set_num_threads(2);
  std::uint64_t seed = 500;
  for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
    for (const Eigen::Index n : {3, 100, 700, 2500}) {
      for (int kind = 0; kind < 3; ++kind) {
        if (n == 2500 && kind != 2) continue;  // keep it fast
        const Cloud x = make_cloud(kind, n, seed), y = make_cloud(kind, n, seed + 1000);
        ++seed;
        for (const double gap : {1e-3, 1e-6}) {
          AuctionEmdOptions o;
          o.cost = cost;
          o.relative_gap = gap;
          o.bidders = 2;
          o.keep_assignment = true;
          const auto a = auction_emd(x, y, o);
          const std::string what = "n=" + std::to_string(n) + " kind=" + std::to_string(kind) +
                                   " cost=" + std::to_string(static_cast<int>(cost)) + " gap=" + std::to_string(gap);
          EXPECT_EQ(a.bidders, 2) << what;
          ASSERT_TRUE(is_permutation(a.assignment, n)) << what;
          EXPECT_NEAR(mean_cost(x, y, a.assignment, cost), a.value, 1e-12 * (1.0 + a.value)) << what;
          EmdExactOptions eo;
          eo.cost = cost;
          expect_bracketed(a, emd_exact(x, y, eo).value, what);
          EXPECT_TRUE(a.status == Status::converged || a.status == Status::precision_limit) << what;
          if (gap == 1e-3) {
            EXPECT_LE(a.gap_bound, 1e-3 * a.value) << what;
          }
        }
      }
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

// The budget holds exactly with two bidders (each reserves bids before placing them), and the
// greedy completion still gives a valid bijection.
TEST(AuctionEmd, AsyncBiddersKeepTheBidBudget) {
  omp_set_num_threads(2);
  const Cloud x = t::scanline_cloud(1500, 40), y = t::scanline_cloud(1500, 41);
  const double exact = emd_exact(x, y).value;
  for (const std::int64_t budget : {1, 1499, 5000}) {
    const auto a = auction_emd(x, y, {.max_bids = budget, .bidders = 2, .keep_assignment = true});
    EXPECT_EQ(a.status, Status::max_bids) << budget;
    EXPECT_LE(a.bids, budget);
    ASSERT_TRUE(is_permutation(a.assignment, 1500)) << budget;
    expect_bracketed(a, exact, "budget " + std::to_string(budget));
  }
  omp_set_num_threads(omp_get_num_procs());
}

// One OpenMP thread (or a nested, serialised team): bidders is capped to the threads there are, and
// with one thread the result is the sequential auction's, bit for bit. Inside an outer parallel region
// the team of two bidders has one thread, which must serve the other's queue too.
TEST(AuctionEmd, AsyncBiddersOnOneThread) {
  const Cloud x = t::clustered_cloud(1200, 42), y = t::clustered_cloud(1200, 43);
  omp_set_num_threads(1);
  const auto sequential = auction_emd(x, y, {.keep_assignment = true});
  const auto capped = auction_emd(x, y, {.bidders = 2, .keep_assignment = true});
  EXPECT_EQ(capped.bidders, 1);
  EXPECT_EQ(capped.assignment, sequential.assignment);
  EXPECT_EQ(capped.bids, sequential.bids);
  omp_set_num_threads(2);
  std::vector<pcdist::metrics::AuctionEmdResult> inner(2);
#pragma omp parallel num_threads(2)
  inner[static_cast<std::size_t>(omp_get_thread_num())] = auction_emd(x, y, {.bidders = 2, .keep_assignment = true});
  omp_set_num_threads(omp_get_num_procs());
  const double exact = emd_exact(x, y).value;
  for (const auto& a : inner) {
    ASSERT_TRUE(is_permutation(a.assignment, 1200));
    expect_bracketed(a, exact, "nested");
    EXPECT_EQ(a.status, Status::converged);
  }
}

// The requirement at defaults: within 0.5% of exact (guarantee 0.1%) on 2048-point uniform and
// scan-line clouds; bids and phases are reported.
TEST(AuctionEmd, DefaultsAreWithinHalfAPercentOfExact) {
  for (int kind : {0, 2}) {
    const Cloud x = make_cloud(kind, 2048, 31);
    const Cloud y = make_cloud(kind, 2048, 32);
    const auto a = auction_emd(x, y);
    const double exact = emd_exact(x, y).value;
    EXPECT_LE((a.value - exact) / exact, 5e-3) << "kind " << kind;
    expect_bracketed(a, exact, "kind " + std::to_string(kind));
    EXPECT_LE(a.gap_bound, 1e-3 * a.value);
    EXPECT_GT(a.bids, 2048);
    EXPECT_GT(a.iterations, 1);
    EXPECT_GT(a.epsilon, 0.0);
  }
}

// final_epsilon alone (relative_gap = 0): the last phase has eps <= final_epsilon and the classical
// bound mean cost <= optimum + eps holds.
TEST(AuctionEmd, FinalEpsilonStopsTheScaling) {
  const Cloud x = t::uniform_cloud(400, 5), y = t::uniform_cloud(400, 6);
  AuctionEmdOptions o;
  o.relative_gap = 0.0;
  o.final_epsilon = 1e-3;
  const auto a = auction_emd(x, y, o);
  const double exact = emd_exact(x, y).value;
  EXPECT_LE(a.epsilon, 1e-3);
  EXPECT_LE(a.value, exact + a.epsilon + 1e-6);
  expect_bracketed(a, exact, "final_epsilon");
  EXPECT_EQ(a.status, Status::converged);
}

// A tiny bid budget: status max_bids, still a bijection, and the reported bound is honest.
TEST(AuctionEmd, BidBudgetReturnsAValidBijection) {
  const Cloud x = t::clustered_cloud(300, 8), y = t::clustered_cloud(300, 9);
  const double exact = emd_exact(x, y).value;
  for (const std::int64_t budget : {1, 50, 299, 1000}) {
    AuctionEmdOptions o;
    o.max_bids = budget;
    o.keep_assignment = true;
    const auto a = auction_emd(x, y, o);
    EXPECT_EQ(a.status, Status::max_bids) << budget;
    EXPECT_LE(a.bids, budget);
    ASSERT_TRUE(is_permutation(a.assignment, 300)) << budget;
    EXPECT_NEAR(mean_cost(x, y, a.assignment, GroundCost::euclidean), a.value, 1e-12);
    expect_bracketed(a, exact, "budget " + std::to_string(budget));
  }
}

// The default budget (max_bids = 0) is finite, kDefaultBidsPerPoint x n, and it is the one that applies:
// the metric reports it, and a run whose own need exceeds a budget of that form stops exactly at it.
std::int64_t integer_param(const pcdist::metrics::MetricOutput& out, const std::string& name) {
  for (const auto& p : out.params) {
    if (p.name == name) return std::get<std::int64_t>(p.value);
  }
  ADD_FAILURE() << "no parameter " << name;
  return -1;
}

TEST(AuctionEmd, DefaultBidBudgetIsFinite) {
  const Cloud x = t::clustered_cloud(200, 21), y = t::clustered_cloud(200, 22);
  const auto spec = pcdist::metrics::auction_emd_spec();
  const auto out = spec.evaluate(x, y);
  EXPECT_EQ(integer_param(out, "max_bids"), pcdist::metrics::kDefaultBidsPerPoint * 200);
  EXPECT_EQ(out.status, Status::converged);
  const auto given = spec.evaluate(x, y, spec.resolve({{"max_bids", std::int64_t{1234}}}));
  EXPECT_EQ(integer_param(given, "max_bids"), 1234);
  AuctionEmdOptions o;
  o.relative_gap = 1e-7;
  o.max_bids = std::int64_t{1} << 40;
  const auto unbounded = auction_emd(x, y, o);
  ASSERT_EQ(unbounded.status, Status::converged);
  o.max_bids = unbounded.bids / 2;
  const auto capped = auction_emd(x, y, o);
  EXPECT_EQ(capped.status, Status::max_bids);
  EXPECT_EQ(capped.bids, unbounded.bids / 2);
  expect_bracketed(capped, emd_exact(x, y).value, "half the bids it needs");
}

// A tight gap on 4096 points: the double-precision stage continues on the kd-tree layout and its pruned
// scans (from 4096 points), still a bijection bracketing the exact value within the requested gap.
TEST(AuctionEmd, DoubleStageOnTheTreeBracketsTheExactValue) {
  const Cloud x = make_cloud(2, 4096, 41), y = make_cloud(2, 4096, 42);
  AuctionEmdOptions o;
  o.relative_gap = 1e-6;  // far below what float prices resolve: the double stage runs
  o.keep_assignment = true;
  const auto a = auction_emd(x, y, o);
  ASSERT_TRUE(is_permutation(a.assignment, 4096));
  EXPECT_NEAR(mean_cost(x, y, a.assignment, GroundCost::euclidean), a.value, 1e-12 * (1.0 + a.value));
  expect_bracketed(a, emd_exact(x, y).value, "double stage on the tree");
  EXPECT_EQ(a.status, Status::converged);
  EXPECT_LE(a.gap_bound, 1e-6 * a.value);
}

// A wide scene against a close copy: the float bound's worst-case rounding margin (a few float units of
// the 100 m extent per point) is a large part of the 0.1 % gap, so the float prices are certified by a dual
// scan in double; the bound stays honest (the exact optimum lies in [value - gap_bound, value]).
TEST(AuctionEmd, WideSceneCertifiedInDoubleBracketsTheExactValue) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<float> ground(0.0f, 80.0f), height(0.0f, 3.0f);
  std::normal_distribution<float> jitter(0.0f, 0.05f);
  Cloud x(4096, 3), y(4096, 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    x.row(i) << ground(rng), ground(rng), height(rng);
    for (int k = 0; k < 3; ++k) y(i, k) = x(i, k) + jitter(rng);
  }
  const double exact = emd_exact(x, y).value;
  // the premise: the float margin 4 u (radius + diameter) exceeds a quarter of the requested gap
  const double u = std::numeric_limits<float>::epsilon(), extent = std::sqrt(2.0 * 80.0 * 80.0 + 9.0);
  ASSERT_GT(4.0 * u * (0.5 * extent + extent), 0.25 * 1e-3 * exact);
  AuctionEmdOptions o;
  o.keep_assignment = true;
  const auto a = auction_emd(x, y, o);
  ASSERT_TRUE(is_permutation(a.assignment, 4096));
  EXPECT_EQ(a.status, Status::converged);
  EXPECT_LE(a.gap_bound, 1e-3 * a.value);
  expect_bracketed(a, exact, "certified in double");
}

// The bound's second scan (the c-transform of the persons' values over X) ends a run whose plain dual
// bound D is just above the target: such a run stops with a gap bound well below its last eps (D alone
// leaves about half of eps, the eps-CS slack of every person); every run still brackets the exact optimum.
TEST(AuctionEmd, ReverseBoundEndsRunsBelowHalfEps) {
  int ended_by_reverse = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const int kind = static_cast<int>(seed % 3);
    const Cloud x = make_cloud(kind, 2048, 60 + seed), y = make_cloud(kind, 2048, 80 + seed);
    const auto a = auction_emd(x, y, AuctionEmdOptions{});
    EXPECT_EQ(a.status, Status::converged);
    expect_bracketed(a, emd_exact(x, y).value, "seed " + std::to_string(seed));
    if (a.gap_bound < 0.4 * a.epsilon) ++ended_by_reverse;
  }
  EXPECT_GE(ended_by_reverse, 2);
}

// A gap target below what double prices can resolve: not "converged" but precision_limit, with an
// honest bound (the same bracket).
TEST(AuctionEmd, UnreachableGapReportsPrecisionLimit) {
  const Cloud x = t::uniform_cloud(64, 31), y = t::uniform_cloud(64, 32);
  AuctionEmdOptions o;
  o.relative_gap = 1e-300;
  o.max_bids = std::int64_t{1} << 40;
  const auto a = auction_emd(x, y, o);
  EXPECT_EQ(a.status, Status::precision_limit);
  EXPECT_GT(a.gap_bound, o.relative_gap * a.value);
  expect_bracketed(a, emd_exact(x, y).value, "precision limit");
}

// The same answer on every CPU: the portable scalar kernels and this build's SIMD kernels (AVX-512 or
// AVX2 with -march=native, the tree's pruned scans) place the same bids, so the
// assignment, bid count and value are identical, on every cloud kind, both costs, with and without the
// kd-tree layout, and with duplicate points (exact ties between objects).
TEST(AuctionEmd, ScalarKernelPlacesTheSameBids) {
  for (const int kind : {0, 1, 2}) {
    for (const Eigen::Index n : {Eigen::Index{300}, Eigen::Index{1500}, Eigen::Index{3500}, Eigen::Index{4200}}) {
      // scan lines only: 3500 (several leaf blocks, against the scalar full scan) and 4200 (the
      // portable pruned scan, from 4096)
      if (n > 1500 && kind != 2) continue;
      Cloud x = make_cloud(kind, n, 40 + static_cast<std::uint64_t>(kind)), y = make_cloud(kind, n, 50);
      y.bottomRows(n / 10) = y.topRows(n / 10);  // duplicates: ties in c_ij + p_j
      for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
        AuctionEmdOptions o;
        o.cost = cost;
        o.keep_assignment = true;
        const auto simd = auction_emd(x, y, o);
        o.scalar_kernel = true;
        const auto scalar = auction_emd(x, y, o);
        const std::string what = "kind " + std::to_string(kind) + " n " + std::to_string(n);
        EXPECT_EQ(simd.assignment, scalar.assignment) << what;
        EXPECT_EQ(simd.bids, scalar.bids) << what;
        EXPECT_EQ(simd.value, scalar.value) << what;
        EXPECT_EQ(simd.gap_bound, scalar.gap_bound) << what;
        EXPECT_EQ(simd.status, Status::converged) << what;
      }
    }
  }
}

// n = 1, identical clouds (0), duplicate points, all points equal, one cloud collapsed to a point.
TEST(AuctionEmd, DegenerateClouds) {
  const Cloud one = t::uniform_cloud(1, 1), other = t::uniform_cloud(1, 2);
  EXPECT_NEAR(auction_emd(one, other).value, (one - other).cast<double>().norm(), 1e-7);
  EXPECT_EQ(auction_emd(one, one).value, 0.0);

  const Cloud x = t::scanline_cloud(500, 3);
  AuctionEmdOptions o;
  o.keep_assignment = true;
  const auto same = auction_emd(x, x, o);
  EXPECT_EQ(same.value, 0.0);
  EXPECT_EQ(same.gap_bound, 0.0);
  EXPECT_TRUE(is_permutation(same.assignment, 500));

  Cloud dup(200, 3);
  dup << t::uniform_cloud(100, 4), t::uniform_cloud(100, 4);  // every point twice
  const Cloud target = t::uniform_cloud(200, 5);
  const auto d = auction_emd(dup, target, o);
  EXPECT_TRUE(is_permutation(d.assignment, 200));
  expect_bracketed(d, emd_exact(dup, target).value, "duplicates");
  EXPECT_EQ(auction_emd(dup, dup).value, 0.0);

  Cloud point(64, 3);
  point.setConstant(0.5f);
  const auto p = auction_emd(point, point, o);
  EXPECT_EQ(p.value, 0.0);
  EXPECT_TRUE(is_permutation(p.assignment, 64));
  const Cloud spread = t::uniform_cloud(64, 6);
  const auto q = auction_emd(point, spread, o);  // every bijection is optimal
  EXPECT_TRUE(is_permutation(q.assignment, 64));
  expect_bracketed(q, emd_exact(point, spread).value, "collapsed X");
}

// d(X, X) = 0; symmetry, scaling (s EMD) and translation hold within the guaranteed gap.
TEST(AuctionEmd, MetricProperties) {
  const Cloud x = t::uniform_cloud(500, 21), y = t::scanline_cloud(500, 22) * 0.2f;
  const auto a = auction_emd(x, y);
  const auto b = auction_emd(y, x);
  EXPECT_NEAR(a.value, b.value, a.gap_bound + b.gap_bound);
  const float s = 3.0f;
  const auto scaled = auction_emd(s * x, s * y);
  EXPECT_NEAR(scaled.value, s * a.value, scaled.gap_bound + s * a.gap_bound + 1e-6);
  Cloud tx = x, ty = y;
  tx.rowwise() += Eigen::RowVector3f(-4.0f, 2.0f, 10.0f);
  ty.rowwise() += Eigen::RowVector3f(-4.0f, 2.0f, 10.0f);
  const auto moved = auction_emd(tx, ty);
  EXPECT_NEAR(moved.value, a.value, moved.gap_bound + a.gap_bound + 1e-5);
  EXPECT_EQ(auction_emd(x, x).value, 0.0);
}

// Well-separated clouds (jittered grid, spacing 1; Y a shuffled copy moved by < 0.15): the auction with a
// tiny relative gap finds the unique optimum, and its gradient matches central finite differences of
// the exact value, both costs.
TEST(AuctionEmd, GradientMatchesFiniteDifferences) {
  Cloud x(27, 3);
  int r = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c, ++r) x.row(r) << static_cast<float>(a), static_cast<float>(b), static_cast<float>(c);
  x = t::jittered(x, 0.03f, 41);
  const Cloud moved = t::jittered(x, 0.05f, 42);
  std::vector<int> order(27);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(43));
  Cloud y(27, 3);
  for (int i = 0; i < 27; ++i) y.row(i) = moved.row(order[static_cast<std::size_t>(i)]);
  for (const GroundCost cost : {GroundCost::euclidean, GroundCost::squared_euclidean}) {
    AuctionEmdOptions o;
    o.cost = cost;
    o.relative_gap = 1e-7;
    o.compute_gradient = true;
    const auto a = auction_emd(x, y, o);
    ASSERT_EQ(a.gradient.rows(), 27);
    const Eigen::MatrixXd fd = t::finite_difference_gradient(
        [&](const Cloud& p) {
          EmdExactOptions eo;
          eo.cost = cost;
          return emd_exact(p, y, eo).value;
        },
        x, 1e-3f);
    EXPECT_LT((a.gradient.cast<double>() - fd).cwiseAbs().maxCoeff(), 2e-4) << static_cast<int>(cost);
  }
}

/// f() must throw std::invalid_argument naming pcdist::metrics::auction_emd and `reason`.
void expect_auction_rejects(const std::function<void()>& f, const std::string& reason) {
  pcdist::testing::expect_invalid_argument(f, "pcdist::metrics::auction_emd", reason);
}

// Empty cloud, NaN, size mismatch, and each bad option throw std::invalid_argument naming the function
// and the reason.
TEST(AuctionEmd, RejectsBadInputAndOptions) {
  const Cloud x = t::uniform_cloud(5, 1);
  expect_auction_rejects([&] { auction_emd(Cloud(0, 3), x); }, "empty");
  Cloud bad = x;
  bad(4, 2) = std::numeric_limits<float>::quiet_NaN();
  expect_auction_rejects([&] { auction_emd(x, bad); }, "non-finite");
  expect_auction_rejects([&] { auction_emd(x, t::uniform_cloud(4, 2)); }, "equal size");
  const auto with = [&](const std::function<void(AuctionEmdOptions&)>& set, const std::string& reason) {
    AuctionEmdOptions o;
    set(o);
    expect_auction_rejects([&] { auction_emd(x, x, o); }, reason);
  };
  with([](AuctionEmdOptions& o) { o.relative_gap = 0.0; }, "no stopping rule");
  with([](AuctionEmdOptions& o) { o.relative_gap = -1.0; }, "relative_gap");
  with([](AuctionEmdOptions& o) { o.relative_gap = std::numeric_limits<double>::quiet_NaN(); }, "relative_gap");
  with([](AuctionEmdOptions& o) { o.final_epsilon = -1e-3; }, "final_epsilon");
  with([](AuctionEmdOptions& o) { o.epsilon_factor = 0.0; }, "epsilon_factor");
  with([](AuctionEmdOptions& o) { o.epsilon_factor = 1.0; }, "epsilon_factor");
  with([](AuctionEmdOptions& o) { o.epsilon_factor = 1.5; }, "epsilon_factor");
  with([](AuctionEmdOptions& o) { o.max_bids = -1; }, "max_bids");
  with([](AuctionEmdOptions& o) { o.bidders = 0; }, "bidders");
}

}  // namespace
