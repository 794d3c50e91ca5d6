#pragma once
/// @file auction_state.hpp
/// The auction's state (internal header of auction_emd.cpp): objects in slots, persons in kd-tree order,
/// prices, the assignment, the cached bids of the dual scan, and the sequential bidding phase.
/// The pruned scans are defined in auction_tree_scan.hpp, the asynchronous phase in auction_async.hpp.
/// Everything here has internal linkage (an unnamed namespace) and only auction_emd.cpp includes it, so
/// the compiler sees the whole auction in one translation unit and inlines its hot paths.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "auction_bid_scan.hpp"
#include "auction_leaf_bounds.hpp"
#include "parallel_policy.hpp"
#include "pcdist/cloud.hpp"
#include "pcdist/metrics/ground_cost.hpp"
#include "soa_cloud.hpp"

namespace pcdist::metrics {
namespace {

using auction::Bid;
using auction::merge_bid;
using auction::reduce_lanes;
using auction::ScanTally;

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

constexpr std::int32_t kPad = 32;  // object count is padded to a multiple of this

struct Bidder;  // one thread of the asynchronous phase (auction_async.hpp)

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
    objects_ = detail::SoaCloud<T>(y, g.centre, 1.0, order, cnt);  // by slot, padding slots at 0
    price_.assign(cnt, std::numeric_limits<T>::infinity());
    object_of_.assign(cnt, -1);
    slot_of_.assign(static_cast<std::size_t>(n_), -1);
    owner_.assign(cnt, -1);
    for (std::int32_t slot = 0; slot < n_; ++slot) {
      const std::int32_t j = order[static_cast<std::size_t>(slot)];
      const auto s = static_cast<std::size_t>(slot);
      price_[s] = T(0);
      object_of_[s] = j;
      slot_of_[static_cast<std::size_t>(j)] = slot;
      slots_.push_back(slot);
    }
    use_tree_ = use_tree;
    if (use_tree) {
      bounds_.build(objects_.x, objects_.y, objects_.z, n_);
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
    persons_ = detail::SoaCloud<T>(x, g.centre, 1.0, person_of_);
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
          bid = tree_scan_avx512(persons_.x[u], persons_.y[u], persons_.z[u], hint, tally);
          hint_[u] = bid.j;
          return bid;
        }
      }
#endif
      // the portable tree scan's per-leaf overhead pays off only on larger clouds (instruction counts
      // of the x86-64-v3 gate build: +22 % at 1024 uniform points); below, the full scan of the same
      // tree-ordered slots, which returns the same bid
      if (n_ >= kPortablePruningFrom) {
        bid = tree_scan(persons_.x[u], persons_.y[u], persons_.z[u], hint, tally);
        hint_[u] = bid.j;
        return bid;
      }
    }
    return scan_slots(0, count_, persons_.x[u], persons_.y[u], persons_.z[u]);
  }

  /// The bid scan over slots [begin, end) (a multiple of 16 long: a chunk, or the whole padded range).
  Bid<T> scan_slots(std::int32_t begin, std::int32_t end, T qx, T qy, T qz) const {
    const auto b = static_cast<std::size_t>(begin);
    Bid<T> bid = auction::scan_run<T, Squared>(objects_.x.data() + b, objects_.y.data() + b, objects_.z.data() + b,
                                               price_.data() + b, end - begin, qx, qy, qz, scalar_);
    bid.j += begin;
    return bid;
  }

  T cost(std::int32_t i, std::int32_t slot) const {
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(slot);
    return auction::pair_cost<T, Squared>(objects_.x[b] - persons_.x[a], objects_.y[b] - persons_.y[a],
                                          objects_.z[b] - persons_.z[a]);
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

  /// run_phase with `bidders` threads bidding at once (auction_async.hpp).
  bool run_phase_async(T eps, std::int64_t& bids, std::int64_t max_bids, int bidders);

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
  /// Sets every object's price p[j] (by row of Y) and refreshes the leaf minima.
  void set_prices(const std::vector<T>& p) {
    for (std::int32_t j = 0; j < n_; ++j)
      price_[static_cast<std::size_t>(slot_of_[static_cast<std::size_t>(j)])] = p[static_cast<std::size_t>(j)];
    refresh_leaf_minima();
  }
  /// Each person's best value u_i = min_j (c_ij + p_j) from the last dual_scan, by row of X.
  std::vector<T> best_values() const {
    std::vector<T> u(static_cast<std::size_t>(n_));
    for (std::size_t k = 0; k < u.size(); ++k) u[static_cast<std::size_t>(person_of_[k])] = cache_w1_[k];
    return u;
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

  /// Person i bids until one bid is committed (run_phase_async, auction_async.hpp).
  void commit_bid(std::int32_t i, T eps, Bidder& me, std::atomic<std::int64_t>& unassigned);

  void refresh_leaf_minima() {
    if (use_tree_) bounds_.refresh(price_);
  }

  // the pruned scans over the kd-tree layout (auction_tree_scan.hpp)
  std::size_t first_leaf(T qx, T qy, T qz, std::int32_t hint) const;
  Bid<T> tree_scan(T qx, T qy, T qz, std::int32_t hint, ScanTally& tally);
  void scan_leaf(std::size_t leaf, T qx, T qy, T qz, Bid<T>& bid, ScanTally& tally);
#if defined(PCDIST_AUCTION_AVX2) && defined(__AVX512F__)
  Bid<float> tree_scan_avx512(float qx, float qy, float qz, std::int32_t hint, ScanTally& tally);
#endif

  std::int32_t n_, count_ = 0;
  bool scalar_ = false;
  detail::SoaCloud<T> objects_;          // centred objects by slot
  std::vector<T> price_;                 // by slot
  detail::SoaCloud<T> persons_;          // centred persons, in tree order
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

}  // namespace
}  // namespace pcdist::metrics
