#include "pcdist/metrics/auction_emd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <omp.h>

#include <fmt/format.h>

#include "assignment_common.hpp"
#include "auction_state.hpp"
#include "auction_tree_scan.hpp"
#include "auction_async.hpp"
#include "pcdist/metrics/validation.hpp"
#include "spec_output.hpp"

// Forward auction (Bertsekas 1988) with epsilon scaling (Bertsekas & Castanon 1989), minimisation form.
// Person i (a point of X) bids for the object j (a point of Y) minimising c_ij + p_j; the bid raises
// p_j by (second best - best) + eps. A phase ends when every person is assigned; then every person is
// within eps of its best object (eps-complementary slackness), so cost <= optimum + n eps.
//
// Files: this one holds the options, the epsilon-scaling driver, the public function and the spec; the
// state and the sequential phase are in auction_state.hpp, the pruned scans in auction_tree_scan.hpp, the
// asynchronous bidders in auction_async.hpp, the kernels in auction_bid_scan.hpp and auction_leaf_bounds.hpp.
//
// Implementation choices:
// - costs on the fly from a centred structure-of-arrays copy of Y; the bid scan (best and second best
//   of c_ij + p_j over all j; the kernels in auction_bid_scan.hpp) runs in float (AVX-512 16 lanes /
//   AVX2 8 lanes / scalar), with a double fallback when eps gets below what float prices can resolve,
//   on the same kd-tree layout and pruned scans (a KITTI scan against its 19064-point interpolated
//   upsampling at gap 1e-3, one thread: 10.4 s with full double scans, 2.2 s pruned); when only the
//   float bound's worst-case rounding margin stands between a phase and the gap, the float prices are
//   certified by one dual scan in double instead (a simulated crop of 18652 points at gap 1e-3: 2.8 s
//   with the double stage, 0.9 s certified);
// - the same answer on every CPU: every kernel computes c_ij bit for bit alike (d^2 = (dx^2 + dy^2) + dz^2
//   without fused multiply-adds, this file is built with -ffp-contract=off; a correctly rounded sqrt),
//   and ties go to the lowest slot, so the scalar, AVX2 and AVX-512 scans return identical bids;
// - from 512 points Y is laid out in kd-tree order with boxes and minimum prices for every chunk (16
//   slots), leaf (128) and block (2048) (auction_leaf_bounds.hpp), and the scan skips every group whose
//   bound dist(q, box) + min price cannot beat the second best (exact, so the bids are those of the
//   full scan; turned off when it prunes little), starting from the leaf of the person's last best
//   object. One bid costs O(#blocks + the near groups), not O(n): on two simulated whole scans (127990
//   points) 1390 of the 128k objects are read per bid, and a solve took 18 s instead of 100 s
//   (2026-12-18; 15.7 s with the persons in kd-tree order as well, below). AVX-512 from 512 points, the
//   portable tree scan (AVX2, scalar) from 4096;
// - persons are bid for in kd-tree order of X (the queue's near-by persons find their near objects in
//   cache); synchronous bidding rounds over threads were measured slower (2.6 vs 1.6 s at 32768 points,
//   one thread: a round's scattered persons lose that locality), so by default the auction bids on one
//   thread (the same assignment on every run);
// - bidders > 1 (opt-in): asynchronous bidding (Bertsekas & Castanon 1991, run_phase_async), each
//   thread bidding for the persons of its own region of the kd-tree order with prices it reads without
//   waiting, committing a bid under the object's lock only while it is still valid; locality is kept, so
//   two threads solved the whole scans in 8.6 s against 18.1 s on one (2026-12-21); which bids win
//   depends on timing, so the assignment can differ between runs, within the same guarantee;
// - the dual scan after each phase (below) runs on all OpenMP threads from 8192 points; it only reads
//   prices, and its sum runs in person order afterwards (the same result on any thread count);
// - between phases prices are kept and only persons that violate eps-CS for the new eps are released
//   (a person's best value can only rise while it holds its object, so the others stay happy);
// - after each phase one full scan computes the dual lower bound
//   D = sum_i min_j (c_ij + p_j) - sum_j p_j <= optimum (weak duality, for any prices), with a margin for
//   the float rounding of c and p, giving the honest gap_bound = value - D / n <= eps (+ rounding).
//   The same scan caches each person's best / second best for its next bid (valid while the price of
//   its best object is unchanged: the cached second best is then a lower bound, so the bid is valid).
//   When the gap is within 2x the target, a second scan, over X, tightens the bound with the c-transform
//   of the persons' values (ReverseBound, 2-3x tighter), which often ends the run a phase earlier: on two
//   whole street scans (131072 points) 9.5M instead of 11.8M bids, 6 phases instead of 7.

namespace pcdist::metrics {
namespace {

constexpr std::string_view kName = "pcdist::metrics::auction_emd";

void validate_options(const AuctionEmdOptions& o) {
  if (!std::isfinite(o.relative_gap) || o.relative_gap < 0.0) {
    throw std::invalid_argument(fmt::format("{}: relative_gap must be finite and >= 0, got {}", kName, o.relative_gap));
  }
  if (!std::isfinite(o.final_epsilon) || o.final_epsilon < 0.0) {
    throw std::invalid_argument(
        fmt::format("{}: final_epsilon must be finite and >= 0, got {}", kName, o.final_epsilon));
  }
  if (o.relative_gap <= 0.0 && o.final_epsilon <= 0.0) {
    throw std::invalid_argument(fmt::format(
        "{}: no stopping rule: relative_gap and final_epsilon are both <= 0 (set one of them > 0)", kName));
  }
  if (!(o.epsilon_factor > 0.0 && o.epsilon_factor < 1.0)) {
    throw std::invalid_argument(
        fmt::format("{}: epsilon_factor must be in (0, 1), got {}", kName, o.epsilon_factor));
  }
  if (o.bidders < 1) {
    throw std::invalid_argument(fmt::format("{}: bidders must be >= 1, got {}", kName, o.bidders));
  }
  if (o.max_bids < 0) {
    throw std::invalid_argument(fmt::format("{}: max_bids must be >= 0 (0 = the default budget), got {}", kName, o.max_bids));
  }
}

/// The bid budget over all phases: max_bids, or kDefaultBidsPerPoint per point when it is 0.
/// Threads that bid at once: the option, at most the OpenMP threads available.
int bidder_threads(const AuctionEmdOptions& o) { return std::max(1, std::min(o.bidders, omp_get_max_threads())); }

std::int64_t bid_budget(const AuctionEmdOptions& o, Eigen::Index n) {
  return o.max_bids > 0 ? o.max_bids : kDefaultBidsPerPoint * static_cast<std::int64_t>(n);
}

struct Outcome {
  std::vector<std::int32_t> assignment;
  double value = 0.0;
  double gap = 0.0;
  double epsilon = 0.0;
  int phases = 0;
  std::int64_t bids = 0;
  Status status = Status::converged;
  std::vector<double> prices;  // of the auction that ran last
  int bidders = 1;             // the largest team of threads that bid
};

enum class Stage { done, budget, need_double };

/// An auction over (persons, objects) built on first use, for the bounds below and the double stage.
template <typename T, bool Squared>
class LazyAuction {
 public:
  LazyAuction(const Cloud& persons, const Cloud& objects, const Geometry& g, bool tree, bool scalar)
      : persons_(persons), objects_(objects), g_(g), tree_(tree), scalar_(scalar) {}

  Auction<T, Squared>& get() {
    if (!auction_) auction_ = std::make_unique<Auction<T, Squared>>(persons_, objects_, g_, tree_, scalar_);
    return *auction_;
  }

 private:
  const Cloud& persons_;
  const Cloud& objects_;
  const Geometry& g_;
  bool tree_, scalar_;
  std::unique_ptr<Auction<T, Squared>> auction_;
};

/// The double-precision auction of a solve (persons X): it certifies the float auction's prices (the dual
/// bound holds for any prices, so evaluated in double it needs no float rounding margin, which is a few
/// float units of the scene's radius per point) and runs the double stage.
template <bool Squared>
using PreciseAuction = LazyAuction<double, Squared>;

/// The precise auction at the float auction's prices and assignment.
template <bool Squared>
Auction<double, Squared>& take_over(PreciseAuction<Squared>& precise, const Auction<float, Squared>& single) {
  Auction<double, Squared>& a = precise.get();
  a.take_state(single);
  a.normalise_prices();
  return a;
}

/// The reversed auction of a solve (persons Y, objects X), for the dual bound improved by the c-transform
/// of the persons' values: with u_i = min_j (c_ij + p_j) from the forward auction's dual scan,
/// p'_j = max_i (u_i - c_ij) <= p_j keeps (u, p') feasible, so D' = sum_i u_i - sum_j p'_j >= D is a lower
/// bound too (weak duality). It is the dual scan of the reversed auction at prices -u; an assignment's own
/// eps-CS slack mostly vanishes from it.
template <typename T, bool Squared>
using ReverseBound = LazyAuction<T, Squared>;

/// D' / n from the forward auction's last dual scan, and its rounding margin.
template <typename T, bool Squared>
double reverse_dual(ReverseBound<T, Squared>& reverse, const Auction<T, Squared>& forward, double& margin) {
  Auction<T, Squared>& r = reverse.get();
  std::vector<T> q = forward.best_values();
  for (T& v : q) v = -v;
  r.set_prices(q);
  r.normalise_prices();
  return r.dual_scan(margin);
}

/// Epsilon-scaling phases at precision T until a stopping rule holds. In the float stage, when the float
/// bound's rounding margin alone is a sizeable part of the requested gap, the prices are certified in
/// double (precise) before the stage goes on; it hands over to double only when eps gets below what
/// float prices resolve.
template <typename T, bool Squared>
Stage run_stage(Auction<T, Squared>& auction, const Cloud& x, const Cloud& y, const AuctionEmdOptions& o,
                double& eps, Outcome& out, PreciseAuction<Squared>& precise, ReverseBound<T, Squared>& reverse) {
  const GroundCost cost = Squared ? GroundCost::squared_euclidean : GroundCost::euclidean;
  constexpr bool is_float = std::is_same_v<T, float>;
  constexpr int kMaxPhases = 200;
  constexpr double kReverseBoundFrom = 2.0;  // reverse bound once the gap is within this factor of the target
  const std::int64_t budget = bid_budget(o, x.rows());
  const int bidders = bidder_threads(o);
  for (;;) {
    const bool complete = bidders > 1 ? auction.run_phase_async(static_cast<T>(eps), out.bids, budget, bidders)
                                      : auction.run_phase(static_cast<T>(eps), out.bids, budget);
    ++out.phases;
    out.epsilon = eps;
    if (!complete) auction.complete_greedily();
    auction.normalise_prices();
    double margin = 0.0;
    const double dual = auction.dual_scan(margin);
    out.assignment = auction.assignment();
    out.value = assignment::assignment_value(x, y, out.assignment, cost);
    out.gap = std::clamp(out.value - dual + margin, 0.0, out.value);
    // the reverse bound costs one more dual scan: only where it may end the run now (it is typically 2-3x
    // tighter than D); when it does not, the next eps is still predicted from D, as without it
    const double wanted = o.relative_gap * out.value;
    if (complete && o.relative_gap > 0.0 && out.gap > wanted && out.gap <= kReverseBoundFrom * wanted) {
      double reverse_margin = 0.0;
      const double improved_dual = reverse_dual(reverse, auction, reverse_margin);
      const double reverse_gap = std::clamp(out.value - improved_dual + reverse_margin, 0.0, out.value);
      if (reverse_gap <= wanted) {
        out.gap = reverse_gap;
        return Stage::done;
      }
    }
    if (!complete) {
      out.status = Status::max_bids;
      return Stage::budget;
    }
    const double target = o.relative_gap * out.value;
    if ((o.relative_gap > 0.0 && out.gap <= target) || (o.final_epsilon > 0.0 && eps <= o.final_epsilon)) {
      return Stage::done;
    }
    if constexpr (is_float) {
      // only when the bound without its margin meets the target (else the certificate cannot either)
      if (o.relative_gap > 0.0 && margin > 0.25 * target && out.gap - margin <= target) {
        double exact_margin = 0.0;
        const double exact_dual = take_over(precise, auction).dual_scan(exact_margin);
        out.gap = std::clamp(out.value - exact_dual + exact_margin, 0.0, out.value);
        if (out.gap <= target) return Stage::done;
      }
    }
    double next = eps * o.epsilon_factor;
    if (o.relative_gap > 0.0 && 0.5 * target < eps) {
      // the gap bound is at most eps (+ rounding), so 0.5 target surely ends the run; the measured
      // gap / eps of this phase predicts a larger eps that ends it too, with far fewer bids (a last
      // phase's bids grow with the eps step; if the prediction fails, the next phase goes on as before)
      const double predicted = 0.8 * target * eps / std::max(out.gap, 1e-300);
      next = std::max({next, 0.5 * target, std::min(predicted, 0.5 * eps)});
    }
    if (o.final_epsilon > 0.0) next = std::max(next, o.final_epsilon);
    const double resolution =
        32.0 * static_cast<double>(std::numeric_limits<T>::epsilon()) * (out.value + auction.max_price());
    if (next < resolution || out.phases >= kMaxPhases) {
      if constexpr (is_float) {
        if (out.phases < kMaxPhases) {
          eps = next;
          return Stage::need_double;
        }
      }
      // the gap target is not met: as precise as double allows, or out of phases (gap_bound stays honest)
      out.status = out.phases >= kMaxPhases ? Status::max_iterations : Status::precision_limit;
      return Stage::done;
    }
    eps = next;
    auction.release_unhappy(static_cast<T>(eps));
  }
}

template <bool Squared>
Outcome solve(const Cloud& x, const Cloud& y, const AuctionEmdOptions& o) {
  const GroundCost cost = Squared ? GroundCost::squared_euclidean : GroundCost::euclidean;
  const Geometry g = make_geometry(x, y, cost);
  Outcome out;
  if (!(g.cost_scale > 0.0)) {  // all points equal: every bijection costs 0
    out.assignment.resize(static_cast<std::size_t>(x.rows()));
    for (Eigen::Index i = 0; i < x.rows(); ++i) out.assignment[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(i);
    return out;
  }
  double eps = g.cost_scale / 8.0;  // first phase: coarse, cheap (few bids per person)
  const bool tree = x.rows() >= 512;  // leaf pruning pays off from a few hundred points
  Auction<float, Squared> single(x, y, g, tree, o.scalar_kernel);
  PreciseAuction<Squared> precise(x, y, g, tree, o.scalar_kernel);
  ReverseBound<float, Squared> reverse(y, x, g, tree, o.scalar_kernel);
  const Stage stage = run_stage(single, x, y, o, eps, out, precise, reverse);
  if (stage != Stage::need_double && o.keep_prices) out.prices = single.prices();
  out.bidders = single.bidders_used();
  if (stage == Stage::need_double) {
    Auction<double, Squared>& stage2 = take_over(precise, single);
    double margin = 0.0;
    (void)stage2.dual_scan(margin);
    stage2.release_unhappy(eps);
    ReverseBound<double, Squared> reverse2(y, x, g, tree, o.scalar_kernel);
    run_stage(stage2, x, y, o, eps, out, precise, reverse2);
    if (o.keep_prices) out.prices = stage2.prices();
    out.bidders = std::max(out.bidders, stage2.bidders_used());
  }
  return out;
}

}  // namespace

AuctionEmdResult auction_emd(const Cloud& x, const Cloud& y, const AuctionEmdOptions& options) {
  require_equal_size_pair(x, y, kName);
  validate_options(options);
  if (x.rows() > std::numeric_limits<std::int32_t>::max() / 2) {
    throw std::invalid_argument(fmt::format("{}: clouds of {} points are too large", kName, x.rows()));
  }
  Outcome out = options.cost == GroundCost::euclidean ? solve<false>(x, y, options) : solve<true>(x, y, options);
  AuctionEmdResult result;
  result.value = out.value;
  result.status = out.status;
  result.iterations = out.phases;
  result.bids = out.bids;
  result.epsilon = out.epsilon;
  result.gap_bound = out.gap;
  result.bidders = out.bidders;
  if (options.compute_gradient || options.compute_gradient_y) {
    CloudGradient gx = assignment::assignment_gradient(x, y, out.assignment, options.cost);
    if (options.compute_gradient_y) result.gradient_y = assignment::gradient_of_targets(gx, out.assignment);
    if (options.compute_gradient) result.gradient = std::move(gx);
  }
  if (options.keep_assignment) result.assignment = std::move(out.assignment);
  if (options.keep_prices) result.prices = std::move(out.prices);
  return result;
}

}  // namespace pcdist::metrics

namespace pcdist::metrics {

MetricSpec auction_emd_spec() {
  MetricSpec s;
  s.name = "emd";
  s.title = "Earth mover's distance (auction)";
  s.definition = "(1/n) sum_i ||x_i - y_phi(i)||, phi the auction's bijection, within gap_bound of the optimum";
  s.equal_sizes = true;
  s.weights = WeightSupport::uniform;
  s.options = {{.name = "relative_gap", .cli_flag = "emd-gap", .type = OptionType::real, .default_value = 1e-3,
                .help = "auction stop: guaranteed gap bound <= this fraction of the value", .minimum = 0.0,
                .minimum_exclusive = true},
               {.name = "max_bids", .cli_flag = "emd-max-bids", .type = OptionType::integer,
                .default_value = std::int64_t{0},
                .help = fmt::format("auction bid budget over all phases (0: {} per point); status max_bids when it runs out",
                                    kDefaultBidsPerPoint),
                .minimum = 0.0},
               {.name = "bidders", .cli_flag = "emd-bidders", .type = OptionType::integer, .default_value = std::int64_t{1},
                .help = "threads that bid at once (at most the OpenMP threads); > 1 is faster on large clouds, but "
                        "the assignment can differ between runs within the gap bound",
                .minimum = 1.0}};
  s.evaluator = [](const Cloud& x, const Cloud& y, const MetricOptions& o, EvaluationRequest request) {
    const double gap = o.real("relative_gap");
    const std::int64_t max_bids = o.integer("max_bids");  // reported as the budget that applied
    auto r = auction_emd(x, y, {.relative_gap = gap, .max_bids = max_bids,
                                .bidders = static_cast<int>(o.integer("bidders")),
                                .compute_gradient = request.gradient_x, .compute_gradient_y = request.gradient_y,
                                .keep_assignment = request.details, .keep_prices = request.details});
    MetricOutput out = detail::spec_output(
        r, {{"relative_gap", gap},          {"max_bids", bid_budget({.max_bids = max_bids}, x.rows())},         {"algorithm", std::string("auction")},
            {"cost", std::string("euclidean")}, {"epsilon", r.epsilon},     {"gap_bound", r.gap_bound},
            {"bids", r.bids},               {"phases", std::int64_t{r.iterations}},
            {"bidders", o.integer("bidders")},  {"bidders_used", std::int64_t{r.bidders}}});
    if (request.details) {
      out.details.indices = {{"assignment", std::move(r.assignment)}};
      out.details.vectors = {{"prices", std::move(r.prices)}};
    }
    return out;
  };
  return s;
}

}  // namespace pcdist::metrics
