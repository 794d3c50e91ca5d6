#pragma once
/// @file auction_async.hpp
/// The auction's asynchronous bidding phase (internal header of auction_emd.cpp; members of Auction,
/// auction_state.hpp): bidders > 1 threads, each bidding for its own region of the kd-tree order with
/// prices it reads without waiting, committing a bid under the object's lock only while it is still valid.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include <omp.h>

#include "auction_state.hpp"

namespace pcdist::metrics {
namespace {

constexpr std::int64_t kBudgetStride = 64;  ///< run_phase_async: bids per budget check
constexpr std::int32_t kLocked = -2;        ///< owner slot value while a thread commits a bid

/// Spin-wait hint for a thread waiting on another (run_phase_async).
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

/// One bidding thread of Auction::run_phase_async. Its queue is its own (no lock: it pops and pushes at the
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
inline void share(std::vector<Bidder>& team, std::size_t t) {
  for (std::size_t k = 0; k < team.size(); ++k) {
    if (k != t && team[t].queue.size() >= 2 && team[k].hungry.load(std::memory_order_relaxed)) team[k].give(team[t].queue);
  }
}

/// Takes up to kBudgetStride bids from the budget left. @return how many (0: the budget is spent)
inline std::int64_t reserve(std::atomic<std::int64_t>& unreserved) {
  std::int64_t left = unreserved.load(std::memory_order_relaxed);
  while (left > 0 && !unreserved.compare_exchange_weak(left, left - std::min(left, kBudgetStride), std::memory_order_relaxed)) {
  }
  return std::min(std::max<std::int64_t>(left, 0), kBudgetStride);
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
template <typename T, bool Squared>
inline bool Auction<T, Squared>::run_phase_async(T eps, std::int64_t& bids, std::int64_t max_bids, int bidders) {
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

/// Person i bids until one bid is committed (run_phase_async).
template <typename T, bool Squared>
inline void Auction<T, Squared>::commit_bid(std::int32_t i, T eps, Bidder& me, std::atomic<std::int64_t>& unassigned) {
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

}  // namespace
}  // namespace pcdist::metrics
