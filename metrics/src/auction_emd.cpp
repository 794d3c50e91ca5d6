#include "pcdist/metrics/auction_emd.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <vector>

#include <omp.h>

#include <fmt/format.h>

#include "assignment_common.hpp"
#include "auction_bid_scan.hpp"
#include "auction_leaf_bounds.hpp"
#include "parallel_policy.hpp"
#include "pcdist/metrics/validation.hpp"
#include "spec_output.hpp"

// Forward auction (Bertsekas 1988) with epsilon scaling (Bertsekas & Castanon 1989), minimisation form.
// Person i (a point of X) bids for the object j (a point of Y) minimising c_ij + p_j; the bid raises
// p_j by (second best - best) + eps. A phase ends when every person is assigned; then every person is
// within eps of its best object (eps-complementary slackness), so cost <= optimum + n eps.
//
// Implementation choices:
// - costs on the fly from a centred structure-of-arrays copy of Y; the bid scan (best and second best
//   of c_ij + p_j over all j; the kernels in auction_bid_scan.hpp) runs in float (AVX-512 16 lanes /
//   AVX2 8 lanes / scalar), with a double fallback when eps gets below what float prices can resolve;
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

namespace pcdist::metrics {
namespace {

using auction::Bid;
using auction::merge_bid;
using auction::reduce_lanes;
using auction::ScanTally;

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

/// Where the clouds live: the common centre and bounds used for the rounding margins.
struct Geometry {
  double centre[3] = {0.0, 0.0, 0.0};
  double radius = 0.0;      ///< max ||p - centre|| over both clouds
  double diameter = 0.0;    ///< ||extent of the joint bounding box||, >= any pair distance
  double cost_scale = 0.0;  ///< upper bound on any c_ij
};

Geometry make_geometry(const Cloud& x, const Cloud& y, GroundCost cost) {
  Geometry g;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (const Cloud* c : {&x, &y}) {
    for (Eigen::Index i = 0; i < c->rows(); ++i) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], static_cast<double>((*c)(i, k)));
        hi[k] = std::max(hi[k], static_cast<double>((*c)(i, k)));
      }
    }
  }
  double ext2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    g.centre[k] = 0.5 * (lo[k] + hi[k]);
    ext2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  g.diameter = std::sqrt(ext2);
  g.radius = 0.5 * g.diameter;  // the bounding-box centre is within half the box diagonal of every point
  g.cost_scale = cost == GroundCost::euclidean ? g.diameter : g.diameter * g.diameter;
  return g;
}

// ---- the auction state ------------------------------------------------------------------------

constexpr std::int32_t kPad = 32;  // object count is padded to a multiple of this

/// Spin-wait hint for a thread waiting on another (run_phase_async).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

template <typename T, bool Squared>
class Auction {
 public:
  /// Objects live in "slots": kd-tree order (auction::tree_order) padded to whole 128-slot leaves, or the
  /// input order padded to kPad when there is no tree (padding slots have price +inf).
  /// scalar: the portable scalar kernels instead of the SIMD ones (same bids; AuctionEmdOptions::scalar_kernel).
  Auction(const Cloud& x, const Cloud& y, const Geometry& g, bool use_tree, bool scalar)
      : n_(static_cast<std::int32_t>(x.rows())), scalar_(scalar) {
    std::vector<double> cy(static_cast<std::size_t>(3 * n_));
    for (std::int32_t i = 0; i < n_; ++i)
      for (int k = 0; k < 3; ++k) cy[static_cast<std::size_t>(3 * i + k)] = static_cast<double>(y(i, k)) - g.centre[k];
    std::vector<std::int32_t> order(static_cast<std::size_t>(n_));
    for (std::int32_t j = 0; j < n_; ++j) order[static_cast<std::size_t>(j)] = j;
    if (use_tree) auction::tree_order(cy, order, 0, n_);
    // the tree layout: whole leaves (auction_leaf_bounds.hpp); else the input order padded to kPad
    const std::int32_t pad = use_tree ? auction::kLeafSlots : kPad;
    count_ = (n_ + pad - 1) / pad * pad;
    const auto cnt = static_cast<std::size_t>(count_);
    yx_.assign(cnt, T(0));
    yy_ = yx_;
    yz_ = yx_;
    price_.assign(cnt, std::numeric_limits<T>::infinity());
    object_of_.assign(cnt, -1);
    slot_of_.assign(static_cast<std::size_t>(n_), -1);
    owner_.assign(cnt, -1);
    for (std::int32_t slot = 0; slot < n_; ++slot) {
      const std::int32_t j = order[static_cast<std::size_t>(slot)];
      const auto s = static_cast<std::size_t>(slot);
      yx_[s] = static_cast<T>(cy[static_cast<std::size_t>(3 * j)]);
      yy_[s] = static_cast<T>(cy[static_cast<std::size_t>(3 * j + 1)]);
      yz_[s] = static_cast<T>(cy[static_cast<std::size_t>(3 * j + 2)]);
      price_[s] = T(0);
      object_of_[s] = j;
      slot_of_[static_cast<std::size_t>(j)] = slot;
      slots_.push_back(slot);
    }
    use_tree_ = use_tree;
    if (use_tree) {
      bounds_.build(yx_, yy_, yz_, n_);
      bounds_.refresh(price_);
    }
    // persons in kd-tree order too (internal person k is x's row person_of_[k]): the queue then visits
    // near persons one after the other, whose near objects are still in cache (measured: 16 % faster at
    // 127990 points than the input order)
    std::vector<double> cx(static_cast<std::size_t>(3 * n_));
    for (std::int32_t i = 0; i < n_; ++i)
      for (int k = 0; k < 3; ++k) cx[static_cast<std::size_t>(3 * i + k)] = static_cast<double>(x(i, k)) - g.centre[k];
    person_of_.resize(static_cast<std::size_t>(n_));
    for (std::int32_t i = 0; i < n_; ++i) person_of_[static_cast<std::size_t>(i)] = i;
    auction::tree_order(cx, person_of_, 0, n_);
    px_.resize(static_cast<std::size_t>(n_));
    py_ = px_;
    pz_ = px_;
    for (std::size_t u = 0; u < px_.size(); ++u) {
      const auto row = static_cast<std::size_t>(3 * person_of_[u]);
      px_[u] = static_cast<T>(cx[row]);
      py_[u] = static_cast<T>(cx[row + 1]);
      pz_[u] = static_cast<T>(cx[row + 2]);
    }
    assigned_.assign(static_cast<std::size_t>(n_), -1);
    cache_j_.assign(static_cast<std::size_t>(n_), -1);
    cache_w1_.assign(static_cast<std::size_t>(n_), T(0));
    cache_w2_ = cache_w1_;
    cache_p_ = cache_w1_;
    hint_.assign(static_cast<std::size_t>(n_), -1);
    queue_.reserve(static_cast<std::size_t>(n_));
    for (std::int32_t i = n_; i-- > 0;) queue_.push_back(i);
    // Rounding margin per point for the dual bound: |c~ - c| (centring, differences, sqrt) and the
    // rounding of c~ + p; constants are generous.
    const double u = static_cast<double>(std::numeric_limits<T>::epsilon());
    const double delta_e = 4.0 * u * (g.radius + g.diameter);
    cost_margin_ = (Squared ? 2.0 * delta_e * g.diameter + 4.0 * u * g.cost_scale : delta_e) + 1e-15;
    unit_ = u;
    cost_scale_ = g.cost_scale;
  }

  /// Continue from another precision's state (prices, assignment), e.g. float -> double.
  template <typename U>
  void take_state(const Auction<U, Squared>& other) {
    std::fill(owner_.begin(), owner_.end(), -1);
    const std::vector<std::int32_t> phi = other.assignment();
    for (std::int32_t j = 0; j < n_; ++j) {
      price_[static_cast<std::size_t>(slot_of_[static_cast<std::size_t>(j)])] = static_cast<T>(other.price_of_object(j));
    }
    for (std::int32_t i = 0; i < n_; ++i) {
      const std::int32_t j = phi[static_cast<std::size_t>(person_of_[static_cast<std::size_t>(i)])];
      assigned_[static_cast<std::size_t>(i)] = j < 0 ? -1 : slot_of_[static_cast<std::size_t>(j)];
      if (j >= 0) owner_[static_cast<std::size_t>(slot_of_[static_cast<std::size_t>(j)])] = i;
    }
    queue_ = other.queue();
    std::fill(cache_j_.begin(), cache_j_.end(), -1);
    refresh_leaf_minima();
  }

  /// Best and second best of c + p over all objects (pruned by the leaves when there is a tree).
  Bid<T> scan(std::int32_t i, ScanTally& tally) {
    const auto u = static_cast<std::size_t>(i);
    if (use_tree_) {
      // the person's last best object: its leaf is scanned first (a good first second best)
      const std::int32_t hint = hint_[u];
      Bid<T> bid;
#if defined(PCDIST_AUCTION_AVX2) && defined(__AVX512F__)
      if constexpr (std::is_same_v<T, float>) {
        if (!scalar_) {
          bid = tree_scan_avx512(px_[u], py_[u], pz_[u], hint, tally);
          hint_[u] = bid.j;
          return bid;
        }
      }
#endif
      // the portable tree scan's per-leaf overhead pays off only on larger clouds (instruction counts
      // of the x86-64-v3 gate build: +22 % at 1024 uniform points); below, the full scan of the same
      // tree-ordered slots, which returns the same bid
      if (n_ >= kPortablePruningFrom) {
        bid = tree_scan(px_[u], py_[u], pz_[u], hint, tally);
        hint_[u] = bid.j;
        return bid;
      }
    }
    return scan_slots(0, count_, px_[u], py_[u], pz_[u]);
  }

  /// The bid scan over slots [begin, end) (a multiple of 16 long: a chunk, or the whole padded range).
  Bid<T> scan_slots(std::int32_t begin, std::int32_t end, T qx, T qy, T qz) const {
    const auto b = static_cast<std::size_t>(begin);
    Bid<T> bid = auction::scan_run<T, Squared>(yx_.data() + b, yy_.data() + b, yz_.data() + b, price_.data() + b,
                                               end - begin, qx, qy, qz, scalar_);
    bid.j += begin;
    return bid;
  }

  T cost(std::int32_t i, std::int32_t slot) const {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(slot);
    return auction::pair_cost<T, Squared>(yx_[b] - px_[a], yy_[b] - py_[a], yz_[b] - pz_[a]);
  }

  /// Person i's next bid, w2 its second best value (the best one if there is no other object): the bid
  /// cached by the last dual_scan while the price of its best object is unchanged (the cached second
  /// best is then a lower bound of the current one, so the bid is still valid), else a scan. Uses up
  /// the cache entry. The price is read as a relaxed atomic: other bidders may be raising it.
  Bid<T> next_bid(std::int32_t i, ScanTally& tally) {
    const auto u = static_cast<std::size_t>(i);
    const std::int32_t cj = cache_j_[u];
    cache_j_[u] = -1;
    if (cj >= 0 &&
        std::atomic_ref<T>(price_[static_cast<std::size_t>(cj)]).load(std::memory_order_relaxed) == cache_p_[u]) {
      return {cj, cache_w1_[u], cache_w2_[u]};
    }
    Bid<T> b = scan(i, tally);
    if (!(b.w2 < std::numeric_limits<T>::infinity())) b.w2 = b.w1;
    return b;
  }

  /// Bids until every person is assigned. False if the bid budget ran out first.
  bool run_phase(T eps, std::int64_t& bids, std::int64_t max_bids) {
    while (!queue_.empty()) {
      if (bids >= max_bids) return false;
      const std::int32_t i = queue_.back();
      queue_.pop_back();
      const Bid<T> b = next_bid(i, tally_);
      const auto j = static_cast<std::size_t>(b.j);
      const T old_price = price_[j];
      price_[j] += (b.w2 - b.w1) + eps;
      if (use_tree_) bounds_.raised(b.j, old_price, price_);
      const std::int32_t previous = owner_[j];
      if (previous >= 0) {
        assigned_[static_cast<std::size_t>(previous)] = -1;
        queue_.push_back(previous);
      }
      owner_[j] = i;
      assigned_[static_cast<std::size_t>(i)] = b.j;
      ++bids;
    }
    return true;
  }

  /// run_phase with `bidders` threads bidding at once (asynchronous auction, Bertsekas & Castanon 1991).
  /// Thread t starts with the persons of its share of the kd-tree order (a region of space, so the
  /// threads mostly bid for different objects). A bid is computed from prices read without waiting,
  /// which can only be stale downwards, and committed under the object's lock only while the object is
  /// still within eps / 2 of the second best seen; its new price w2 + eps - c_ij then keeps eps-CS (every
  /// other price only rose since the scan), otherwise the person bids again. An evicted person joins the
  /// evicting thread's queue; a thread out of persons gets half of another's queue (Bidder).
  /// @note The phase ends with every person eps-happy, as run_phase, but which bids win depends on
  ///   timing: the assignment can differ between runs (the gap guarantee does not). The scans read the
  ///   prices and leaf minima as they are written by other threads (aligned 4/8-byte values, so never
  ///   torn on x86-64; every value read is at most the current one, so the bounds stay lower bounds).
  ///   Each thread reserves the budget kBudgetStride bids at a time, so the budget holds exactly.
  bool run_phase_async(T eps, std::int64_t& bids, std::int64_t max_bids, int bidders) {
    std::vector<Bidder> team(static_cast<std::size_t>(bidders));
    std::atomic<std::int64_t> unassigned{static_cast<std::int64_t>(queue_.size())};
    std::atomic<std::int64_t> unreserved{std::max<std::int64_t>(0, max_bids - bids)};  // bids left to hand out
    std::atomic<bool> out_of_bids{false};
    std::atomic<std::int64_t> placed{0};
#pragma omp parallel num_threads(bidders)
    {
      // the persons split by the team that actually runs (smaller than asked for when nested); each
      // thread pops from the back, as run_phase does
#pragma omp single
      {
        const int size = omp_get_num_threads();
        bidders_used_ = std::max(bidders_used_, size);
        for (const std::int32_t i : queue_) team[static_cast<std::size_t>(static_cast<std::int64_t>(i) * size / n_)].queue.push_back(i);
      }  // implicit barrier: every queue is filled before anyone bids
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      Bidder& me = team[t];
      std::int64_t allowance = 0, mine = 0;  // bids reserved from the budget and not yet placed; placed
      while (!out_of_bids.load(std::memory_order_relaxed)) {
        if (allowance == 0 && (allowance = reserve(unreserved)) == 0) {
          out_of_bids = true;
          break;
        }
        if (me.queue.empty() && !me.unwrap()) {
          if (unassigned.load(std::memory_order_acquire) == 0) break;
          me.hungry.store(true, std::memory_order_relaxed);
          cpu_relax();
          continue;
        }
        share(team, t);
        const std::int32_t i = me.queue.back();
        me.queue.pop_back();
        commit_bid(i, eps, me, unassigned);
        --allowance;
        ++mine;
      }
      placed.fetch_add(mine, std::memory_order_relaxed);
    }
    queue_.clear();
    for (Bidder& b : team) {
      queue_.insert(queue_.end(), b.queue.begin(), b.queue.end());
      queue_.insert(queue_.end(), b.gift.begin(), b.gift.end());
      tally_ += b.tally;
    }
    bids += placed.load();
    return unassigned.load() == 0;
  }

  /// Shifts prices so the smallest is 0 (changes nothing but keeps float prices small).
  void normalise_prices() {
    T lo = std::numeric_limits<T>::infinity();
    for (const std::int32_t s : slots_) lo = std::min(lo, price_[static_cast<std::size_t>(s)]);
    for (const std::int32_t s : slots_) price_[static_cast<std::size_t>(s)] -= lo;
    // The leaf bounds prune little when a person's near-best objects fill whole regions (far-apart
    // clusters): then the plain scan over all slots is cheaper.
    if (use_tree_ && tally_.queries > 0 && static_cast<double>(tally_.scanned) > 0.4 * static_cast<double>(tally_.queries) * count_) {
      use_tree_ = false;
    }
    tally_ = {};
    refresh_leaf_minima();
  }

  /// Full scan with the current prices: caches every person's bid and returns the dual lower bound
  /// D~ / n = (1/n) (sum_i min_j (c~_ij + p_j) - sum_j p_j) and the rounding margin of it.
  double dual_scan(double& margin) {
    // the scans are independent (prices are only read); the sum runs in person order afterwards, so
    // the result does not depend on the thread count
    const bool parallel = n_ >= parallel::kAuctionDualScanMinPoints;
    std::int64_t scanned = 0, queries = 0;
#pragma omp parallel for schedule(static) reduction(+ : scanned, queries) if (parallel)
    for (std::int32_t i = 0; i < n_; ++i) {
      const auto u = static_cast<std::size_t>(i);
      ScanTally tally;
      const Bid<T> b = scan(i, tally);
      scanned += tally.scanned;
      queries += tally.queries;
      cache_j_[u] = b.j;
      cache_w1_[u] = b.w1;
      cache_w2_[u] = b.w2 < std::numeric_limits<T>::infinity() ? b.w2 : b.w1;
      cache_p_[u] = price_[static_cast<std::size_t>(b.j)];
    }
    tally_ += ScanTally{scanned, queries};
    double sum = 0.0;
    for (std::size_t u = 0; u < cache_w1_.size(); ++u) sum += static_cast<double>(cache_w1_[u]);
    for (const std::int32_t s : slots_) sum -= static_cast<double>(price_[static_cast<std::size_t>(s)]);
    margin = cost_margin_ + 2.0 * unit_ * (cost_scale_ + max_price());
    return sum / static_cast<double>(n_);
  }

  /// Releases every person that is not within eps of its best value (from the last dual_scan).
  void release_unhappy(T eps) {
    queue_.clear();
    for (std::int32_t i = n_; i-- > 0;) {
      const auto u = static_cast<std::size_t>(i);
      const std::int32_t j = assigned_[u];
      if (j < 0) {
        queue_.push_back(i);
        continue;
      }
      if (cost(i, j) + price_[static_cast<std::size_t>(j)] > cache_w1_[u] + eps) {
        assigned_[u] = -1;
        owner_[static_cast<std::size_t>(j)] = -1;
        queue_.push_back(i);
      }
    }
  }

  /// Budget exhausted: give each unassigned person the cheapest free object (a valid bijection).
  void complete_greedily() {
    std::vector<std::int32_t> free_objects;
    for (const std::int32_t s : slots_) {
      if (owner_[static_cast<std::size_t>(s)] < 0) free_objects.push_back(s);
    }
    for (const std::int32_t i : queue_) {
      std::size_t best = 0;
      T best_cost = std::numeric_limits<T>::infinity();
      for (std::size_t k = 0; k < free_objects.size(); ++k) {
        const T c = cost(i, free_objects[k]);
        if (c < best_cost) {
          best_cost = c;
          best = k;
        }
      }
      const std::int32_t j = free_objects[best];
      free_objects[best] = free_objects.back();
      free_objects.pop_back();
      owner_[static_cast<std::size_t>(j)] = i;
      assigned_[static_cast<std::size_t>(i)] = j;
    }
    queue_.clear();
  }

  /// Largest price (after normalise_prices this is the price spread).
  double max_price() const {
    T pmax = T(0);
    for (const std::int32_t s : slots_) pmax = std::max(pmax, price_[static_cast<std::size_t>(s)]);
    return static_cast<double>(pmax);
  }

  std::vector<double> prices() const {
    std::vector<double> p(static_cast<std::size_t>(n_));
    for (std::int32_t j = 0; j < n_; ++j) p[static_cast<std::size_t>(j)] = static_cast<double>(price_of_object(j));
    return p;
  }
  T price_of_object(std::int32_t j) const {
    return price_[static_cast<std::size_t>(slot_of_[static_cast<std::size_t>(j)])];
  }
  /// phi: row of X -> row of Y (-1 where unassigned).
  std::vector<std::int32_t> assignment() const {
    std::vector<std::int32_t> phi(static_cast<std::size_t>(n_), -1);
    for (std::size_t k = 0; k < phi.size(); ++k) {
      if (assigned_[k] >= 0) phi[static_cast<std::size_t>(person_of_[k])] = object_of_[static_cast<std::size_t>(assigned_[k])];
    }
    return phi;
  }
  const std::vector<std::int32_t>& queue() const { return queue_; }
  /// The largest team that ran a phase (1 if run_phase_async never ran).
  int bidders_used() const { return bidders_used_; }

 private:
  static constexpr std::int32_t kPortablePruningFrom = 4096;  ///< tree_scan from this many points

  static constexpr std::int64_t kBudgetStride = 64;  ///< run_phase_async: bids per budget check
  static constexpr std::int32_t kLocked = -2;        ///< owner_ value while a thread commits a bid

  /// One bidding thread of run_phase_async. Its queue is its own (no lock: it pops and pushes at the
  /// back). A thread out of persons raises `hungry`; a thread that sees it hands over the front half of
  /// its queue (the persons it would bid for last) through the hungry one's `gift`, under `mutex`.
  struct alignas(64) Bidder {
    std::vector<std::int32_t> queue;
    ScanTally tally;
    alignas(64) std::atomic<bool> hungry{false};
    std::atomic<bool> has_gift{false};
    std::mutex mutex;  // guards gift
    std::vector<std::int32_t> gift;

    /// Called by another thread: moves the front half of `from` (that thread's queue) into gift.
    void give(std::vector<std::int32_t>& from) {
      const auto half = static_cast<std::ptrdiff_t>(from.size() / 2);
      const std::lock_guard<std::mutex> lock(mutex);
      gift.insert(gift.end(), from.begin(), from.begin() + half);
      from.erase(from.begin(), from.begin() + half);
      has_gift.store(true, std::memory_order_release);
      hungry.store(false, std::memory_order_relaxed);
    }
    /// Takes the gifts that arrived into the (empty) queue. @return whether there were any
    bool unwrap() {
      if (!has_gift.load(std::memory_order_acquire)) return false;
      const std::lock_guard<std::mutex> lock(mutex);
      queue.swap(gift);
      gift.clear();
      has_gift.store(false, std::memory_order_relaxed);
      return !queue.empty();
    }
  };

  /// Hands half of team[t]'s queue to every hungry thread (while it has two persons or more).
  static void share(std::vector<Bidder>& team, std::size_t t) {
    for (std::size_t k = 0; k < team.size(); ++k) {
      if (k != t && team[t].queue.size() >= 2 && team[k].hungry.load(std::memory_order_relaxed)) team[k].give(team[t].queue);
    }
  }

  /// Takes up to kBudgetStride bids from the budget left. @return how many (0: the budget is spent)
  static std::int64_t reserve(std::atomic<std::int64_t>& unreserved) {
    std::int64_t left = unreserved.load(std::memory_order_relaxed);
    while (left > 0 && !unreserved.compare_exchange_weak(left, left - std::min(left, kBudgetStride), std::memory_order_relaxed)) {
    }
    return std::min(std::max<std::int64_t>(left, 0), kBudgetStride);
  }

  /// Person i bids until one bid is committed (run_phase_async).
  void commit_bid(std::int32_t i, T eps, Bidder& me, std::atomic<std::int64_t>& unassigned) {
    const auto u = static_cast<std::size_t>(i);
    for (;;) {
      const Bid<T> b = next_bid(i, me.tally);
      const auto j = static_cast<std::size_t>(b.j);
      const T c = cost(i, b.j);
      std::atomic_ref<std::int32_t> owner(owner_[j]);
      std::int32_t previous = owner.load(std::memory_order_relaxed);
      while (previous == kLocked ||
             !owner.compare_exchange_weak(previous, kLocked, std::memory_order_acquire, std::memory_order_relaxed)) {
        if (previous == kLocked) {
          cpu_relax();
          previous = owner.load(std::memory_order_relaxed);
        }
      }
      std::atomic_ref<T> price(price_[j]);
      const T old_price = price.load(std::memory_order_relaxed);
      if (!(c + old_price <= b.w2 + T(0.5) * eps)) {  // raised since the scan: no longer a best object
        owner.store(previous, std::memory_order_release);
        continue;
      }
      price.store((b.w2 - c) + eps, std::memory_order_relaxed);
      if (use_tree_) bounds_.raised(b.j, old_price, price_);
      assigned_[u] = b.j;
      if (previous >= 0) {
        assigned_[static_cast<std::size_t>(previous)] = -1;
        me.queue.push_back(previous);
      } else {
        unassigned.fetch_sub(1, std::memory_order_release);
      }
      owner.store(i, std::memory_order_release);
      return;
    }
  }

  void refresh_leaf_minima() {
    if (use_tree_) bounds_.refresh(price_);
  }

  /// The leaf scanned first: that of the hint slot (the person's last best object), else a guess.
  std::size_t first_leaf(T qx, T qy, T qz, std::int32_t hint) const {
    return hint >= 0 ? bounds_.leaf_of_slot(hint) : bounds_.likely_best_leaf(qx, qy, qz);
  }

  /// Best and second best of c + p by branch and bound: a first leaf, then every block, leaf and chunk
  /// whose bound is at most the second best so far (LeafBounds::visit_near_leaves), chunks scanned with
  /// scan_slots. The same bid as the full scan (groups with bound == second best are scanned, so ties too).
  Bid<T> tree_scan(T qx, T qy, T qz, std::int32_t hint, ScanTally& tally) {
    ++tally.queries;
    const std::size_t first = first_leaf(qx, qy, qz, hint);
    Bid<T> bid{-1, std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity()};
    scan_leaf(first, qx, qy, qz, bid, tally);
    bounds_.visit_near_leaves(
        qx, qy, qz, first, [&](T bound) { return bound <= bid.w2; },
        [&](std::size_t leaf) { scan_leaf(leaf, qx, qy, qz, bid, tally); });
    return bid;
  }

  /// Folds the chunks of a leaf that may beat the second best into bid.
  void scan_leaf(std::size_t leaf, T qx, T qy, T qz, Bid<T>& bid, ScanTally& tally) {
    alignas(64) T chunk_bound[16];
    bounds_.chunk_bounds(leaf, qx, qy, qz, chunk_bound);
    for (std::int32_t k = 0; k < auction::kChunksPerLeaf; ++k) {
      if (!(chunk_bound[k] <= bid.w2)) continue;
      const std::int32_t s0 = bounds_.begin(leaf) + k * auction::kChunk;
      tally.scanned += auction::kChunk;
      merge_bid(bid, scan_slots(s0, s0 + auction::kChunk, qx, qy, qz));
    }
  }

#if defined(PCDIST_AUCTION_AVX2) && defined(__AVX512F__)
  /// tree_scan with the running best / second best in AVX-512 registers (same bid).
  Bid<float> tree_scan_avx512(float qx, float qy, float qz, std::int32_t hint, ScanTally& tally) {
    ++tally.queries;
    const __m512 bx = _mm512_set1_ps(qx), by = _mm512_set1_ps(qy), bz = _mm512_set1_ps(qz);
    const float inf = std::numeric_limits<float>::infinity();
    const __m512 vinf = _mm512_set1_ps(inf);
    const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    __m512 best = vinf, sec = vinf;
    __m512i arg = _mm512_setzero_si512();
    // whether the second best so far is below a bound: the second smallest of the lanes' bests and
    // seconds is below it iff at least two of them are (no reduction across lanes)
    const auto second_best_below = [&](float bound) {
      const __m512 b = _mm512_set1_ps(bound);
      return __builtin_popcount(_mm512_cmp_ps_mask(best, b, _CMP_LT_OQ)) +
                 __builtin_popcount(_mm512_cmp_ps_mask(sec, b, _CMP_LT_OQ)) >= 2;
    };
    // scans the chunks of one leaf that may beat the second best into the registers
    const auto scan_leaf_in_registers = [&](std::size_t leaf) {
      alignas(64) float chunk_bound[16];
      bounds_.chunk_bounds(leaf, qx, qy, qz, chunk_bound);
      for (std::int32_t k = 0; k < auction::kChunksPerLeaf; ++k) {
        if (second_best_below(chunk_bound[k])) continue;
        const std::int32_t j = bounds_.begin(leaf) + k * auction::kChunk;
        tally.scanned += auction::kChunk;
        const __m512 dx = _mm512_sub_ps(_mm512_loadu_ps(yx_.data() + j), bx);
        const __m512 dy = _mm512_sub_ps(_mm512_loadu_ps(yy_.data() + j), by);
        const __m512 dz = _mm512_sub_ps(_mm512_loadu_ps(yz_.data() + j), bz);
        __m512 c = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
        if constexpr (!Squared) c = _mm512_sqrt_ps(c);
        const __m512 v = _mm512_add_ps(c, _mm512_loadu_ps(price_.data() + j));
        const __m512i idx = _mm512_add_epi32(lane, _mm512_set1_epi32(j));
        // leaves come in bound order, not slot order: on a tie the lower slot wins, as in one scan
        const __mmask16 eq = _mm512_cmp_ps_mask(v, best, _CMP_EQ_OQ);
        const __mmask16 take = _mm512_cmp_ps_mask(v, best, _CMP_LT_OQ) | _mm512_mask_cmplt_epi32_mask(eq, idx, arg);
        sec = _mm512_min_ps(sec, _mm512_max_ps(best, v));
        best = _mm512_min_ps(best, v);
        arg = _mm512_mask_mov_epi32(arg, take, idx);
      }
    };
    const std::size_t first = first_leaf(qx, qy, qz, hint);
    scan_leaf_in_registers(first);
    bounds_.visit_near_leaves(
        qx, qy, qz, first, [&](float bound) { return !second_best_below(bound); }, scan_leaf_in_registers);
    alignas(64) float bb[16], ss[16];
    alignas(64) std::int32_t aa[16];
    _mm512_store_ps(bb, best);
    _mm512_store_ps(ss, sec);
    _mm512_store_si512(aa, arg);
    return reduce_lanes<float>(bb, ss, aa, 16);
  }
#endif

  std::int32_t n_, count_ = 0;
  bool scalar_ = false;
  std::vector<T> yx_, yy_, yz_, price_;  // objects by slot, structure of arrays
  std::vector<T> px_, py_, pz_;          // persons, in tree order
  std::vector<std::int32_t> person_of_;  // internal person -> row of X
  std::vector<std::int32_t> object_of_, slot_of_, slots_;
  std::vector<std::int32_t> owner_, assigned_, queue_;  // owner_ by slot, assigned_ person -> slot
  std::vector<std::int32_t> cache_j_;
  std::vector<T> cache_w1_, cache_w2_, cache_p_;
  std::vector<std::int32_t> hint_;  // person -> slot of its last scanned best object (-1: none yet)
  auction::LeafBounds<T, Squared> bounds_;  // chunks, leaves and blocks of the kd-tree over Y (unused without)
  bool use_tree_ = false;
  int bidders_used_ = 1;
  ScanTally tally_;  // tree_scan's work since the last phase end (all threads)
  double cost_margin_ = 0.0, unit_ = 0.0, cost_scale_ = 0.0;
};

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

/// Epsilon-scaling phases at precision T until a stopping rule holds.
template <typename T, bool Squared>
Stage run_stage(Auction<T, Squared>& auction, const Cloud& x, const Cloud& y, const AuctionEmdOptions& o,
                double& eps, Outcome& out) {
  const GroundCost cost = Squared ? GroundCost::squared_euclidean : GroundCost::euclidean;
  constexpr bool is_float = std::is_same_v<T, float>;
  constexpr int kMaxPhases = 200;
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
    if (!complete) {
      out.status = Status::max_bids;
      return Stage::budget;
    }
    const double target = o.relative_gap * out.value;
    if ((o.relative_gap > 0.0 && out.gap <= target) || (o.final_epsilon > 0.0 && eps <= o.final_epsilon)) {
      return Stage::done;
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
    if constexpr (is_float) {
      if (o.relative_gap > 0.0 && margin > 0.25 * target) {
        eps = next;
        return Stage::need_double;  // float rounding alone would exceed the requested gap
      }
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
  const Stage stage = run_stage(single, x, y, o, eps, out);
  if (stage != Stage::need_double && o.keep_prices) out.prices = single.prices();
  out.bidders = single.bidders_used();
  if (stage == Stage::need_double) {
    Auction<double, Squared> precise(x, y, g, false, o.scalar_kernel);
    precise.take_state(single);
    double margin = 0.0;
    precise.normalise_prices();
    (void)precise.dual_scan(margin);
    precise.release_unhappy(eps);
    run_stage(precise, x, y, o, eps, out);
    if (o.keep_prices) out.prices = precise.prices();
    out.bidders = std::max(out.bidders, precise.bidders_used());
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
