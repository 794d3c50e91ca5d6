#include "directed_hausdorff.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <omp.h>

#include "simd_lanes.hpp"

namespace pcdist::metrics {
namespace {

using simd::FloatLanes;
using simd::kLanes;

// Below this many x·y pairs, one thread (a parallel region costs more than the search).
constexpr double kParallelMinPairs = 4.0e6;
// Blocks on each side of x's Morton position searched before the best-first search.
constexpr Eigen::Index kNearBlocks = 2;
// Points searched first, in random order: their largest nearest distance is the first bound.
constexpr Eigen::Index kProbes = 64;


/// Morton (z-order) codes on a 2^10 grid per axis over the bounding box of both clouds.
struct MortonGrid {
  std::array<float, 3> low{}, scale{};  // scale: cells per metre
  MortonGrid(const Cloud& a, const Cloud& b) {
    std::array<float, 3> hi{};
    for (int k = 0; k < 3; ++k) {
      low[k] = std::min(a.col(k).minCoeff(), b.col(k).minCoeff());
      hi[k] = std::max(a.col(k).maxCoeff(), b.col(k).maxCoeff());
      scale[k] = hi[k] > low[k] ? 1023.0f / (hi[k] - low[k]) : 0.0f;
    }
  }
  /// Spreads the low 10 bits of v to every third bit.
  static std::uint64_t spread(std::uint64_t v) {
    v = (v | (v << 16)) & 0x030000FFull;
    v = (v | (v << 8)) & 0x0300F00Full;
    v = (v | (v << 4)) & 0x030C30C3ull;
    v = (v | (v << 2)) & 0x09249249ull;
    return v;
  }
  [[nodiscard]] std::uint64_t code(const Cloud& c, Eigen::Index i) const {
    std::array<std::uint64_t, 3> cell{};
    for (int k = 0; k < 3; ++k) cell[k] = static_cast<std::uint64_t>(std::clamp((c(i, k) - low[k]) * scale[k], 0.0f, 1023.0f));
    return spread(cell[0]) | (spread(cell[1]) << 1) | (spread(cell[2]) << 2);
  }
};

/// A cloud in Morton order: codes, original rows, padded columns and each block's bounding box.
struct MortonCloud {
  std::vector<std::uint32_t> codes;
  std::vector<std::int32_t> rows;
  simd::PaddedColumns cols;
  std::vector<std::array<float, 6>> boxes;        // per block of kLanes points: min xyz, max xyz
  std::vector<std::array<float, 6>> super_boxes;  // per group of `group` consecutive blocks
  Eigen::Index group = 8;                         // blocks per group: ~sqrt(blocks), so both levels are short
  Eigen::Index points = 0;

  static std::vector<std::uint64_t> sorted_keys(const Cloud& c, const MortonGrid& grid) {
    std::vector<std::uint64_t> keys(static_cast<std::size_t>(c.rows()));  // code << 32 | row: ties by row
    for (Eigen::Index i = 0; i < c.rows(); ++i) keys[i] = grid.code(c, i) << 32 | static_cast<std::uint64_t>(i);
    // LSD radix sort on the 30 code bits, 10 at a time: stable, so equal codes stay in row order (the
    // same order as sorting the keys; 5-10x faster than std::sort at 4096 points)
    std::vector<std::uint64_t> scratch(keys.size());
    for (int shift = 32; shift < 62; shift += 10) {
      std::array<std::uint32_t, 1025> start{};
      for (const auto k : keys) ++start[((k >> shift) & 1023u) + 1];
      for (std::size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
      for (const auto k : keys) scratch[start[(k >> shift) & 1023u]++] = k;
      keys.swap(scratch);
    }
    return keys;
  }
  static std::vector<std::int32_t> rows_of(const std::vector<std::uint64_t>& keys) {
    std::vector<std::int32_t> r(keys.size());
    for (std::size_t s = 0; s < keys.size(); ++s) r[s] = static_cast<std::int32_t>(keys[s] & 0xFFFFFFFFull);
    return r;
  }
  MortonCloud(const Cloud& c, const std::vector<std::uint64_t>& keys)
      : rows(rows_of(keys)), cols(c, rows), points(c.rows()) {
    codes.resize(keys.size());
    for (std::size_t s = 0; s < keys.size(); ++s) codes[s] = static_cast<std::uint32_t>(keys[s] >> 32);
    const Eigen::Index blocks = cols.size() / kLanes;
    boxes.resize(static_cast<std::size_t>(blocks));
    for (Eigen::Index b = 0; b < blocks; ++b) {
      auto& box = boxes[b];
      box = {cols.x[b * kLanes], cols.y[b * kLanes], cols.z[b * kLanes], cols.x[b * kLanes], cols.y[b * kLanes], cols.z[b * kLanes]};
      for (Eigen::Index s = b * kLanes + 1; s < std::min((b + 1) * kLanes, points); ++s) {
        box[0] = std::min(box[0], cols.x[s]), box[3] = std::max(box[3], cols.x[s]);
        box[1] = std::min(box[1], cols.y[s]), box[4] = std::max(box[4], cols.y[s]);
        box[2] = std::min(box[2], cols.z[s]), box[5] = std::max(box[5], cols.z[s]);
      }
    }
    group = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::sqrt(static_cast<double>(blocks))), 4, 256);
    super_boxes.resize(static_cast<std::size_t>((blocks + group - 1) / group));
    for (Eigen::Index b = 0; b < blocks; ++b) {
      auto& sup = super_boxes[b / group];
      if (b % group == 0) sup = boxes[b];
      for (int k = 0; k < 3; ++k) sup[k] = std::min(sup[k], boxes[b][k]), sup[k + 3] = std::max(sup[k + 3], boxes[b][k + 3]);
    }
  }
  [[nodiscard]] Eigen::Index blocks() const { return static_cast<Eigen::Index>(boxes.size()); }
};

/// Squared distance from p to a box, made a little smaller (relative 1e-5) so that rounding never lets a
/// box look farther than a point inside it.
float box_squared_distance(const std::array<float, 6>& box, float px, float py, float pz) {
  const float dx = std::max({box[0] - px, 0.0f, px - box[3]});
  const float dy = std::max({box[1] - py, 0.0f, py - box[4]});
  const float dz = std::max({box[2] - pz, 0.0f, pz - box[5]});
  return (dx * dx + dy * dy + dz * dz) * (1.0f - 1e-5f);
}

/// A fixed pseudo-random order of n items (splitmix64 Fisher-Yates; it affects the work, never the result).
std::vector<std::int32_t> random_order(Eigen::Index n) {
  std::vector<std::int32_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = order.size(); i > 1; --i) {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    std::swap(order[i - 1], order[static_cast<std::size_t>(z % i)]);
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
  /// One point's search: the point and the nearest point of B found so far.
  struct Query {
    std::int32_t from;
    float x, y, z;
    float nearest = std::numeric_limits<float>::infinity();
    std::int32_t nearest_row = std::numeric_limits<std::int32_t>::max();
  };

  /// Scores block blk for q; false when q has a point closer than the bound (q is not the maximum).
  bool scan_block(Eigen::Index blk, Query& q) const {
    const FloatLanes d = simd::squared_distances(simd::broadcast(q.x), simd::broadcast(q.y), simd::broadcast(q.z), b_.cols, blk * kLanes);
    const float block_min = simd::min_lane(d);  // padding lanes: ~3e36, never the nearest
    if (rank(block_min, q.from) < bound_.load(std::memory_order_relaxed)) return false;
    if (block_min <= q.nearest) {
      for (int l = 0; l < kLanes; ++l) {
        const Eigen::Index s = blk * kLanes + l;
        if (d[l] < q.nearest || (d[l] == q.nearest && s < b_.points && b_.rows[s] < q.nearest_row)) {
          q.nearest = d[l];
          q.nearest_row = b_.rows[s];
        }
      }
    }
    return true;
  }

  /// A completed search: q's nearest distance, the new maximum if it ranks higher.
  void offer(const Query& q) {
    const std::uint64_t r = rank(q.nearest, q.from);
#pragma omp critical(pcdist_directed_hausdorff)
    if (r > bound_.load(std::memory_order_relaxed)) {
      best_ = Maximum{q.nearest, q.from, q.nearest_row};
      bound_.store(r, std::memory_order_relaxed);
    }
  }

 public:
  DirectedSearch(const MortonCloud& a, const MortonCloud& b) : a_(a), b_(b) {}

  /// Searches point `slot` of A (Morton position), its search starting at B's Morton position `start`.
  void visit(Eigen::Index slot, Eigen::Index start) {
    Query q{a_.rows[slot], a_.cols.x[slot], a_.cols.y[slot], a_.cols.z[slot]};
    const Eigen::Index blocks = b_.blocks();
    // usually enough: a block next to x's Morton position holds a point closer than the bound
    const Eigen::Index b0 = std::min<Eigen::Index>(start / kLanes, blocks - 1);
    const Eigen::Index near_low = std::max<Eigen::Index>(0, b0 - kNearBlocks), near_high = std::min(blocks, b0 + kNearBlocks + 1);
    for (Eigen::Index step = 0; step <= 2 * kNearBlocks; ++step) {
      const Eigen::Index blk = step % 2 == 0 ? b0 + step / 2 : b0 - (step + 1) / 2;
      if (blk >= near_low && blk < near_high && !scan_block(blk, q)) return;
    }
    // else best first: the groups by box distance, nearest first (selected one at a time: most searches
    // end in the first), until no group's box is nearer than the nearest point (those hold nothing nearer,
    // so, the nearest being >= the bound, nothing below the bound either)
    thread_local std::vector<float> group_distance;
    group_distance.resize(b_.super_boxes.size());
    for (std::size_t g = 0; g < b_.super_boxes.size(); ++g) group_distance[g] = box_squared_distance(b_.super_boxes[g], q.x, q.y, q.z);
    for (;;) {
      const auto next = std::min_element(group_distance.begin(), group_distance.end());
      if (!(*next <= q.nearest)) break;  // also ends when all are visited (inf)
      *next = std::numeric_limits<float>::infinity();
      const Eigen::Index g = next - group_distance.begin();
      for (Eigen::Index blk = g * b_.group; blk < std::min(blocks, (g + 1) * b_.group); ++blk) {
        if ((blk >= near_low && blk < near_high) || box_squared_distance(b_.boxes[blk], q.x, q.y, q.z) > q.nearest) continue;
        if (!scan_block(blk, q)) return;
      }
    }
    offer(q);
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
#pragma omp parallel num_threads(parallel ? omp_get_max_threads() : 1)
    {
#pragma omp single nowait
      threads_ = omp_get_num_threads();
      Eigen::Index last = -2, start = 0;  // this thread's previous slot and its start in B (merge pointer)
#pragma omp for schedule(dynamic, 256)
      for (Eigen::Index slot = 0; slot < n; ++slot) {
        const std::uint32_t code = a_.codes[slot];
        if (slot != last + 1) start = std::lower_bound(b_.codes.begin(), b_.codes.end(), code) - b_.codes.begin();
        while (start < b_.points && b_.codes[start] < code) ++start;
        last = slot;
        if (!probed[slot]) visit(slot, start);
      }
    }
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
  const MortonCloud mx(x, MortonCloud::sorted_keys(x, grid));
  const MortonCloud my(y, MortonCloud::sorted_keys(y, grid));
  const bool parallel = static_cast<double>(x.rows()) * static_cast<double>(y.rows()) >= kParallelMinPairs;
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
