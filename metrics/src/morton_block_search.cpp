#include "morton_block_search.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include <omp.h>

#include "morton_blocks.hpp"
#include "simd_lanes.hpp"

namespace pcdist::metrics::morton {
namespace {

using simd::broadcast;
using simd::FloatLanes;
using simd::IntLanes;
using simd::kLanes;
using simd::load;

// Lanes are read and written through arrays, not vector subscripts: GCC 12 with -fsanitize=shift,bounds
// (scripts/test_checked.sh) miscompiled this file's subscripts of vector-extension values (wrong rows).
template <class V, class T>
std::array<T, kLanes> lanes_of(const V& v) {
  std::array<T, kLanes> a;
  __builtin_memcpy(a.data(), &v, sizeof v);
  return a;
}
/// Bit l set: lane l of the comparison result v is true.
unsigned lane_mask(const IntLanes& v) {
  const auto a = lanes_of<IntLanes, std::int32_t>(v);
  unsigned mask = 0;
  for (int l = 0; l < kLanes; ++l) mask |= (a[static_cast<std::size_t>(l)] != 0 ? 1u : 0u) << l;
  return mask;
}

/// Squared distance between two boxes (min xyz, max xyz), made a little smaller (relative 1e-5) so that
/// rounding never lets a box look farther than a point pair inside them (as box_squared_distance).
float box_box_squared_distance(const std::array<float, 6>& a, const std::array<float, 6>& b) {
  float s = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const float gap = std::max({b[k] - a[k + 3], a[k] - b[k + 3], 0.0f});
    s += gap * gap;
  }
  return s * (1.0f - 1e-5f);
}

/// kLanes query points (padding lanes: best = -1, never improved, never asking for a block) and the
/// nearest reference point found so far for each.
struct QueryBlock {
  FloatLanes x, y, z;
  FloatLanes best;
  IntLanes arg;
  IntLanes tied = IntLanes{};  ///< scan_fast saw a distance equal to a lane's nearest so far

  [[nodiscard]] FloatLanes distances(const MortonCloud& ref, Eigen::Index s) const {
    const FloatLanes dx = x - broadcast(ref.cols.x[s]), dy = y - broadcast(ref.cols.y[s]), dz = z - broadcast(ref.cols.z[s]);
    return dx * dx + dy * dy + dz * dz;  // the brute-force pass's expression, bit for bit
  }
  /// Keeps (d, row) where it beats (best, arg): nearer, or as near with a lower row.
  static void fold_exact(const FloatLanes& d, const IntLanes& row, FloatLanes& best, IntLanes& arg) {
    const IntLanes better = (d < best) | ((d == best) & (row < arg));
    best = better ? d : best;
    arg = better ? row : arg;
  }
  /// Folds the points of reference block `blk` into the lanes' nearest, ties to the lower row.
  void scan_exact(const MortonCloud& ref, Eigen::Index blk) {
    const Eigen::Index end = std::min((blk + 1) * kLanes, ref.points);
    for (Eigen::Index s = blk * kLanes; s < end; ++s) fold_exact(distances(ref, s), broadcast(ref.rows[s]), best, arg);
  }
  /// scan_exact without the row comparison, on two independent chains (even and odd points) merged
  /// exactly: the same result unless some distance equals a lane's nearest so far, which sets `tied`
  /// (the caller then searches again with scan_exact). About 2x faster: the chain of compare and blend
  /// is what limits the scan.
  void scan_fast(const MortonCloud& ref, Eigen::Index blk) {
    const Eigen::Index end = std::min((blk + 1) * kLanes, ref.points);
    FloatLanes best1 = best;
    IntLanes arg1 = arg;
    Eigen::Index s = blk * kLanes;
    for (; s + 1 < end; s += 2) {
      const FloatLanes d0 = distances(ref, s), d1 = distances(ref, s + 1);
      tied |= (d0 == best) | (d1 == best1);
      const IntLanes nearer0 = d0 < best, nearer1 = d1 < best1;
      best = nearer0 ? d0 : best;
      arg = nearer0 ? broadcast(ref.rows[s]) : arg;
      best1 = nearer1 ? d1 : best1;
      arg1 = nearer1 ? broadcast(ref.rows[s + 1]) : arg1;
    }
    if (s < end) {
      const FloatLanes d0 = distances(ref, s);
      tied |= d0 == best;
      const IntLanes nearer0 = d0 < best;
      best = nearer0 ? d0 : best;
      arg = nearer0 ? broadcast(ref.rows[s]) : arg;
    }
    fold_exact(best1, arg1, best, arg);
  }
  template <bool kExact>
  void scan(const MortonCloud& ref, Eigen::Index blk) {
    if constexpr (kExact) {
      scan_exact(ref, blk);
    } else {
      scan_fast(ref, blk);
    }
  }
  [[nodiscard]] bool any_tied() const { return lane_mask(tied) != 0; }
  /// Whether some lane's point is nearer to `box` than (or as near as) its nearest so far.
  [[nodiscard]] bool may_improve(const std::array<float, 6>& box) const {
    const FloatLanes zero = FloatLanes{};
    const auto gap = [&](const FloatLanes& q, float lo, float hi) {
      const FloatLanes below = broadcast(lo) - q, above = q - broadcast(hi);
      const FloatLanes g = below > above ? below : above;
      return g > zero ? g : zero;
    };
    const FloatLanes gx = gap(x, box[0], box[3]), gy = gap(y, box[1], box[4]), gz = gap(z, box[2], box[5]);
    return lane_mask((gx * gx + gy * gy + gz * gz) * (1.0f - 1e-5f) <= best) != 0;
  }
  [[nodiscard]] float largest_nearest() const {
    const auto b = lanes_of<FloatLanes, float>(best);
    return *std::max_element(b.begin(), b.end());
  }
};

/// The reference's block boxes as structure of arrays (kLanes boxes per vector), padded with empty
/// boxes at +inf (never near anything).
struct BoxColumns {
  std::array<std::vector<float>, 3> lo, hi;
  explicit BoxColumns(const MortonCloud& ref) {
    const auto padded = static_cast<std::size_t>((ref.blocks() + kLanes - 1) / kLanes * kLanes + kLanes);
    for (int k = 0; k < 3; ++k) {
      lo[k].assign(padded, std::numeric_limits<float>::infinity());
      hi[k].assign(padded, std::numeric_limits<float>::infinity());
      for (std::size_t b = 0; b < ref.boxes.size(); ++b) {
        lo[k][b] = ref.boxes[b][k];
        hi[k][b] = ref.boxes[b][k + 3];
      }
    }
  }
  /// Bit l set: box b + l is at most `bound` from `box` (box-to-box squared distance, shrunk as above).
  [[nodiscard]] unsigned near_mask(std::size_t b, const std::array<float, 6>& box, float bound) const {
    FloatLanes d = FloatLanes{};
    for (int k = 0; k < 3; ++k) {
      const FloatLanes below = load(&lo[k][b]) - broadcast(box[k + 3]), above = broadcast(box[k]) - load(&hi[k][b]);
      FloatLanes gap = below > above ? below : above;
      gap = gap > FloatLanes{} ? gap : FloatLanes{};
      d += gap * gap;
    }
    return lane_mask(d * (1.0f - 1e-5f) <= broadcast(bound));
  }
};

/// The nearest reference points of query block qb: the reference blocks at its Morton position first
/// (a small largest_nearest early), then the groups near enough, their blocks kLanes at a time by box
/// distance, and of those the blocks near enough to one of the lanes' points.
template <bool kExact>
QueryBlock search_block(const MortonCloud& q, const MortonCloud& ref, const BoxColumns& boxes, Eigen::Index qb) {
  const Eigen::Index first = qb * kLanes, valid = std::min<Eigen::Index>(kLanes, q.points - first);
  const Eigen::Index blocks = ref.blocks();
  QueryBlock block{load(&q.cols.x[first]), load(&q.cols.y[first]), load(&q.cols.z[first]), {}, {}};
  std::array<float, kLanes> best{};
  for (int l = 0; l < kLanes; ++l) best[static_cast<std::size_t>(l)] = l < valid ? std::numeric_limits<float>::infinity() : -1.0f;
  __builtin_memcpy(&block.best, best.data(), sizeof block.best);
  block.arg = broadcast(std::numeric_limits<std::int32_t>::max());
  const std::uint32_t code = q.codes[static_cast<std::size_t>(first + valid / 2)];
  const Eigen::Index start = std::lower_bound(ref.codes.begin(), ref.codes.end(), code) - ref.codes.begin();
  const Eigen::Index b0 = std::min<Eigen::Index>(start / kLanes, blocks - 1);
  const Eigen::Index near_low = std::max<Eigen::Index>(0, b0 - kNearBlocks), near_high = std::min(blocks, b0 + kNearBlocks + 1);
  for (Eigen::Index blk = near_low; blk < near_high; ++blk) block.scan<kExact>(ref, blk);
  float bound = block.largest_nearest();
  const auto& box = q.boxes[static_cast<std::size_t>(qb)];
  for (std::size_t g = 0; g < ref.super_boxes.size(); ++g) {
    if (box_box_squared_distance(box, ref.super_boxes[g]) > bound) continue;
    const Eigen::Index end = std::min(blocks, static_cast<Eigen::Index>(g + 1) * ref.group);
    for (Eigen::Index b = static_cast<Eigen::Index>(g) * ref.group; b < end; b += kLanes) {
      unsigned mask = boxes.near_mask(static_cast<std::size_t>(b), box, bound);
      if (end - b < kLanes) mask &= (1u << (end - b)) - 1u;
      while (mask != 0) {
        const Eigen::Index blk = b + __builtin_ctz(mask);
        mask &= mask - 1u;
        if ((blk >= near_low && blk < near_high) || !block.may_improve(ref.boxes[static_cast<std::size_t>(blk)])) continue;
        block.scan<kExact>(ref, blk);
        bound = block.largest_nearest();
      }
    }
  }
  return block;
}

std::vector<std::int32_t> search(const MortonCloud& q, const MortonCloud& ref, bool parallel, int& threads) {
  const BoxColumns boxes(ref);
  std::vector<std::int32_t> index(static_cast<std::size_t>(q.points));
  threads = 1;
#pragma omp parallel num_threads(parallel ? omp_get_max_threads() : 1)
  {
#pragma omp single nowait
    threads = omp_get_num_threads();
#pragma omp for schedule(dynamic, 16)
    for (Eigen::Index qb = 0; qb < q.blocks(); ++qb) {
      QueryBlock block = search_block<false>(q, ref, boxes, qb);
      if (block.any_tied()) block = search_block<true>(q, ref, boxes, qb);  // equal distances: ties by row
      const Eigen::Index first = qb * kLanes, valid = std::min<Eigen::Index>(kLanes, q.points - first);
      const auto arg = lanes_of<IntLanes, std::int32_t>(block.arg);
      for (Eigen::Index l = 0; l < valid; ++l) index[static_cast<std::size_t>(q.rows[static_cast<std::size_t>(first + l)])] = arg[static_cast<std::size_t>(l)];
    }
  }
  return index;
}

}  // namespace

std::vector<std::int32_t> block_nearest(const Cloud& query, const Cloud& reference, bool parallel, int& threads) {
  const MortonGrid grid(query, reference);
  return search(MortonCloud(query, grid), MortonCloud(reference, grid), parallel, threads);
}

BlockNeighbors block_nearest_both(const Cloud& x, const Cloud& y, bool parallel) {
  const MortonGrid grid(x, y);
  const MortonCloud mx(x, grid), my(y, grid);
  BlockNeighbors r;
  r.x_to_y = search(mx, my, parallel, r.threads);
  int backward = 1;
  r.y_to_x = search(my, mx, parallel, backward);
  r.threads = std::max(r.threads, backward);
  return r;
}

}  // namespace pcdist::metrics::morton
