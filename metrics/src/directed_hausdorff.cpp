#include "directed_hausdorff.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <limits>
#include <numeric>
#include <vector>

#include <omp.h>

#include "morton_blocks.hpp"
#include "parallel_policy.hpp"
#include "pcdist/random.hpp"

namespace pcdist::metrics {
namespace {

using morton::MortonCloud;
using morton::MortonGrid;
using morton::Query;

// Points searched first, in random order: their largest nearest distance is the first bound.
constexpr Eigen::Index kProbes = 64;


/// A fixed pseudo-random order of n items (Fisher-Yates with SplitMix64; it affects the work, never the result).
std::vector<std::int32_t> random_order(Eigen::Index n) {
  std::vector<std::int32_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  SplitMix64 rng(SplitMix64::kGamma);
  for (std::size_t i = order.size(); i > 1; --i) {
    std::swap(order[i - 1], order[static_cast<std::size_t>(rng.next() % i)]);
  }
  return order;
}

/// The order of candidates for the maximum as one integer: by squared distance, then the lower point
/// (non-negative floats order as their bits). 0 is below every candidate.
std::uint64_t rank(float squared, std::int32_t point) {
  std::uint32_t bits = 0;
  __builtin_memcpy(&bits, &squared, sizeof bits);
  return static_cast<std::uint64_t>(bits) << 32 | (0xFFFFFFFFull - static_cast<std::uint32_t>(point));
}

/// The running maximum: squared distance, point, its nearest.
struct Maximum {
  float squared = -1.0f;
  std::int32_t from = std::numeric_limits<std::int32_t>::max();
  std::int32_t nearest = 0;
};

class DirectedSearch {
 public:
  DirectedSearch(const MortonCloud& a, const MortonCloud& b) : a_(a), b_(b) {}

  /// Searches point `slot` of A (Morton position), starting at B's Morton position `start`; stops at
  /// the first point of B that ranks it below the maximum so far.
  void visit(Eigen::Index slot, Eigen::Index start) {
    const std::int32_t from = a_.rows[slot];
    Query q{a_.cols.x[slot], a_.cols.y[slot], a_.cols.z[slot]};
    const auto below_bound = [&](float block_min) { return rank(block_min, from) < bound_.load(std::memory_order_relaxed); };
    if (morton::nearest_in(b_, start, q, below_bound)) offer(Maximum{q.nearest, from, q.nearest_row});
  }

  /// A completed search: the new maximum if it ranks higher.
  void offer(const Maximum& m) {
    const std::uint64_t r = rank(m.squared, m.from);
#pragma omp critical(pcdist_directed_hausdorff)
    if (r > bound_.load(std::memory_order_relaxed)) {
      best_ = m;
      bound_.store(r, std::memory_order_relaxed);
    }
  }

  /// Every point of A: the probes in random order, then the rest in Morton order.
  void run(bool parallel) {
    const Eigen::Index n = a_.points;
    const std::vector<std::int32_t> order = random_order(n);
    const Eigen::Index probes = std::min(kProbes, n);
    std::vector<char> probed(static_cast<std::size_t>(n), 0);
    for (Eigen::Index p = 0; p < probes; ++p) {
      const Eigen::Index slot = order[p];
      probed[slot] = 1;
      visit(slot, std::lower_bound(b_.codes.begin(), b_.codes.end(), a_.codes[slot]) - b_.codes.begin());
    }
    threads_ = morton::for_each_in_order(a_, b_, parallel, [&](Eigen::Index slot, Eigen::Index start) {
      if (!probed[slot]) visit(slot, start);
    });
  }

  [[nodiscard]] const Maximum& best() const { return best_; }
  [[nodiscard]] int threads() const { return threads_; }

 private:
  const MortonCloud& a_;
  const MortonCloud& b_;
  Maximum best_;
  std::atomic<std::uint64_t> bound_{0};  // rank of best_, read without the lock (it only grows)
  int threads_ = 1;
};

DirectedHausdorff finish(const Maximum& m, const Cloud& a, const Cloud& b) {
  DirectedHausdorff out;
  out.from = m.from;
  out.nearest = m.nearest;
  for (int k = 0; k < 3; ++k) {
    const double d = static_cast<double>(a(m.from, k)) - static_cast<double>(b(m.nearest, k));
    out.squared += d * d;
  }
  return out;
}

}  // namespace

EarlyBreakHausdorff early_break_hausdorff(const Cloud& x, const Cloud& y) {
  const MortonGrid grid(x, y);
  const MortonCloud mx(x, grid);
  const MortonCloud my(y, grid);
  const bool parallel = static_cast<double>(x.rows()) * static_cast<double>(y.rows()) >= parallel::kSearchMinPairs;
  DirectedSearch forward(mx, my), backward(my, mx);
  forward.run(parallel);
  backward.run(parallel);
  EarlyBreakHausdorff out;
  out.forward = finish(forward.best(), x, y);
  out.backward = finish(backward.best(), y, x);
  out.threads = std::max(forward.threads(), backward.threads());
  return out;
}

}  // namespace pcdist::metrics
