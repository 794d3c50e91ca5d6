#pragma once
/// @file auction_leaf_bounds.hpp
/// Lower bounds of an auction bid's values c(q, y_j) + p_j over groups of objects, for the branch and
/// bound of auction_emd.cpp's bid scan (internal header).
///
/// The objects live in slots ordered by a kd-tree whose splits fall on multiples of 16 slots and give
/// the left side a power of two of them (tree_order), so every aligned run of 16, 128 or 2048 slots is
/// a subtree, a compact region: a chunk (16 slots, one AVX-512 vector), a leaf (8 chunks) and a block
/// (16 leaves). For a group B with bounding box box(B) and minimum price m_B, every object j in it has
///   c(q, y_j) + p_j >= bound(q, B) = (dist(q, box(B)) [squared for the squared cost] + m_B) (1 - 64 u),
/// u the unit roundoff of T (the shrink absorbs the rounding of the bound itself). The bid scan visits
/// the blocks, leaves and chunks whose bound is at most its running second best (visit_near_leaves):
/// exactly the bid of a full scan, as the second best only falls while it scans. One query costs
/// O(#blocks + 16 #near blocks) bounds and scans only the near chunks.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#ifdef __AVX2__
#include <immintrin.h>
#endif
#ifdef __AVX512F__
// gcc 12 warns about the undefined upper halves inside its own AVX-512 headers (_mm512_undefined_ps in
// _mm512_max_ps; a false positive), as auction_bid_scan.hpp notes
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace pcdist::metrics::auction {

inline constexpr std::int32_t kChunk = 16;          ///< slots per chunk
inline constexpr std::int32_t kChunksPerLeaf = 8;   ///< a leaf: 128 slots
inline constexpr std::int32_t kLeavesPerBlock = 16; ///< a block: 2048 slots
inline constexpr std::int32_t kLeafSlots = kChunk * kChunksPerLeaf;

/// Orders order[b, e) (indices into the 3 x n coordinates c) as the kd-tree: split along the widest axis
/// of the range's bounding box, the left side the largest power of two of chunks below the range's
/// chunk count (so that aligned runs of 2^k chunks are subtrees), recursively down to one chunk.
inline void tree_order(const std::vector<double>& c, std::vector<std::int32_t>& order, std::int32_t b, std::int32_t e) {
  const std::int32_t chunks = (e - b + kChunk - 1) / kChunk;
  if (chunks <= 1) return;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::int32_t r = b; r < e; ++r)
    for (int k = 0; k < 3; ++k) {
      const double v = c[static_cast<std::size_t>(3 * order[static_cast<std::size_t>(r)] + k)];
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
  const std::int32_t left = static_cast<std::int32_t>(std::bit_floor(static_cast<std::uint32_t>(chunks - 1)));
  const std::int32_t mid = b + left * kChunk;
  std::nth_element(order.begin() + b, order.begin() + mid, order.begin() + e, [&](std::int32_t p, std::int32_t q) {
    return c[static_cast<std::size_t>(3 * p + axis)] < c[static_cast<std::size_t>(3 * q + axis)];
  });
  tree_order(c, order, b, mid);
  tree_order(c, order, mid, e);
}

/// Axis-aligned boxes with a minimum price each, structure of arrays, padded with boxes of minimum
/// price +inf (bound +inf) so that bounds16 may read 16 boxes from any group start.
template <typename T>
struct PricedBoxes {
  std::vector<T> lo[3], hi[3], min_price;

  void assign(std::size_t count) {
    const std::size_t size = (count + 15) / 16 * 16 + 16;
    for (int k = 0; k < 3; ++k) {
      lo[k].assign(size, T(0));
      hi[k].assign(size, T(0));
    }
    min_price.assign(size, std::numeric_limits<T>::infinity());
  }

  /// out[k] = bound(q, box first + k) for k < 16.
  template <bool Squared>
  void bounds16(std::size_t first, T qx, T qy, T qz, T* out) const {
    constexpr T shrink = T(1) - T(64) * std::numeric_limits<T>::epsilon();
#ifdef __AVX512F__
    if constexpr (std::is_same_v<T, float>) {
      // per axis: max(0, lo - q, q - hi), the distance from q to the box along that axis
      const __m512 zero = _mm512_setzero_ps();
      const __m512 vx = _mm512_set1_ps(qx), vy = _mm512_set1_ps(qy), vz = _mm512_set1_ps(qz);
      const __m512 gx = _mm512_max_ps(zero, _mm512_max_ps(_mm512_sub_ps(_mm512_loadu_ps(&lo[0][first]), vx),
                                                          _mm512_sub_ps(vx, _mm512_loadu_ps(&hi[0][first]))));
      const __m512 gy = _mm512_max_ps(zero, _mm512_max_ps(_mm512_sub_ps(_mm512_loadu_ps(&lo[1][first]), vy),
                                                          _mm512_sub_ps(vy, _mm512_loadu_ps(&hi[1][first]))));
      const __m512 gz = _mm512_max_ps(zero, _mm512_max_ps(_mm512_sub_ps(_mm512_loadu_ps(&lo[2][first]), vz),
                                                          _mm512_sub_ps(vz, _mm512_loadu_ps(&hi[2][first]))));
      __m512 d = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(gx, gx), _mm512_mul_ps(gy, gy)), _mm512_mul_ps(gz, gz));
      if constexpr (!Squared) d = _mm512_sqrt_ps(d);
      _mm512_storeu_ps(out, _mm512_mul_ps(_mm512_add_ps(d, _mm512_loadu_ps(&min_price[first])), _mm512_set1_ps(shrink)));
      return;
    }
#endif
#ifdef __AVX2__
    if constexpr (std::is_same_v<T, float>) {
      const __m256 zero = _mm256_setzero_ps();
      const __m256 vx = _mm256_set1_ps(qx), vy = _mm256_set1_ps(qy), vz = _mm256_set1_ps(qz);
      for (std::size_t h = 0; h < 16; h += 8) {
        const std::size_t b = first + h;
        const __m256 gx = _mm256_max_ps(zero, _mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(&lo[0][b]), vx),
                                                            _mm256_sub_ps(vx, _mm256_loadu_ps(&hi[0][b]))));
        const __m256 gy = _mm256_max_ps(zero, _mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(&lo[1][b]), vy),
                                                            _mm256_sub_ps(vy, _mm256_loadu_ps(&hi[1][b]))));
        const __m256 gz = _mm256_max_ps(zero, _mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(&lo[2][b]), vz),
                                                            _mm256_sub_ps(vz, _mm256_loadu_ps(&hi[2][b]))));
        __m256 d = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(gx, gx), _mm256_mul_ps(gy, gy)), _mm256_mul_ps(gz, gz));
        if constexpr (!Squared) d = _mm256_sqrt_ps(d);
        _mm256_storeu_ps(out + h,
                         _mm256_mul_ps(_mm256_add_ps(d, _mm256_loadu_ps(&min_price[b])), _mm256_set1_ps(shrink)));
      }
      return;
    }
#endif
    for (std::size_t k = 0; k < 16; ++k) {
      const std::size_t b = first + k;
      const T gx = std::max(T(0), std::max(lo[0][b] - qx, qx - hi[0][b]));
      const T gy = std::max(T(0), std::max(lo[1][b] - qy, qy - hi[1][b]));
      const T gz = std::max(T(0), std::max(lo[2][b] - qz, qz - hi[2][b]));
      T d = gx * gx + gy * gy + gz * gz;
      if constexpr (!Squared) d = std::sqrt(d);
      out[k] = (d + min_price[b]) * shrink;
    }
  }
};

/// Chunks, leaves and blocks over the slots, with their boxes and minimum prices kept current.
template <typename T, bool Squared>
class LeafBounds {
 public:
  /// Boxes of the groups of slots [0, objects) (in tree_order) with coordinates x, y, z by slot; slots
  /// from `objects` on are padding (price +inf). Call refresh before the first query.
  void build(const std::vector<T>& x, const std::vector<T>& y, const std::vector<T>& z, std::int32_t objects) {
    const auto groups = [](std::int32_t count, std::int32_t size) { return static_cast<std::size_t>((count + size - 1) / size); };
    chunk_count_ = groups(objects, kChunk);
    leaf_count_ = groups(objects, kLeafSlots);
    block_count_ = groups(static_cast<std::int32_t>(leaf_count_), kLeavesPerBlock);
    chunks_.assign(chunk_count_);
    leaves_.assign(leaf_count_);
    blocks_.assign(block_count_);
    const auto fit = [](PricedBoxes<T>& boxes, std::size_t g, const T* lo, const T* hi) {
      for (int k = 0; k < 3; ++k) {
        boxes.lo[k][g] = lo[k];
        boxes.hi[k][g] = hi[k];
      }
    };
    const T inf = std::numeric_limits<T>::infinity();
    const auto box_of = [&](std::int32_t s0, std::int32_t s1, T* lo, T* hi) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = inf;
        hi[k] = -inf;
      }
      for (std::int32_t s = s0; s < std::min(s1, objects); ++s) {
        const T c[3] = {x[static_cast<std::size_t>(s)], y[static_cast<std::size_t>(s)], z[static_cast<std::size_t>(s)]};
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], c[k]);
          hi[k] = std::max(hi[k], c[k]);
        }
      }
    };
    T lo[3], hi[3];
    for (std::size_t c = 0; c < chunk_count_; ++c) {
      box_of(static_cast<std::int32_t>(c) * kChunk, static_cast<std::int32_t>(c + 1) * kChunk, lo, hi);
      fit(chunks_, c, lo, hi);
    }
    for (std::size_t l = 0; l < leaf_count_; ++l) {
      box_of(static_cast<std::int32_t>(l) * kLeafSlots, static_cast<std::int32_t>(l + 1) * kLeafSlots, lo, hi);
      fit(leaves_, l, lo, hi);
    }
    for (std::size_t b = 0; b < block_count_; ++b) {
      box_of(static_cast<std::int32_t>(b) * kLeafSlots * kLeavesPerBlock,
             static_cast<std::int32_t>(b + 1) * kLeafSlots * kLeavesPerBlock, lo, hi);
      fit(blocks_, b, lo, hi);
    }
  }

  std::size_t leaf_count() const { return leaf_count_; }
  static std::int32_t begin(std::size_t leaf) { return static_cast<std::int32_t>(leaf) * kLeafSlots; }
  static std::int32_t end(std::size_t leaf) { return static_cast<std::int32_t>(leaf + 1) * kLeafSlots; }
  static std::size_t leaf_of_slot(std::int32_t slot) { return static_cast<std::size_t>(slot / kLeafSlots); }

  /// Recomputes every minimum price from price (by slot; padding slots +inf).
  void refresh(const std::vector<T>& price) {
    for (std::size_t c = 0; c < chunk_count_; ++c) chunks_.min_price[c] = chunk_minimum(c, price);
    for (std::size_t l = 0; l < leaf_count_; ++l) leaves_.min_price[l] = group_minimum(chunks_, l, kChunksPerLeaf, chunk_count_);
    for (std::size_t b = 0; b < block_count_; ++b) blocks_.min_price[b] = group_minimum(leaves_, b, kLeavesPerBlock, leaf_count_);
  }

  /// The price of slot rose from old_price (prices only rise): a minimum changes only if it was it.
  void raised(std::int32_t slot, T old_price, const std::vector<T>& price) {
    const auto c = static_cast<std::size_t>(slot / kChunk);
    if (old_price > chunks_.min_price[c]) return;
    chunks_.min_price[c] = chunk_minimum(c, price);
    const std::size_t l = c / kChunksPerLeaf;
    if (old_price > leaves_.min_price[l]) return;
    leaves_.min_price[l] = group_minimum(chunks_, l, kChunksPerLeaf, chunk_count_);
    const std::size_t b = l / kLeavesPerBlock;
    if (old_price > blocks_.min_price[b]) return;
    blocks_.min_price[b] = group_minimum(leaves_, b, kLeavesPerBlock, leaf_count_);
  }

  /// out[k] = bound of chunk k of leaf (k < 8; out holds 16).
  void chunk_bounds(std::size_t leaf, T qx, T qy, T qz, T* out) const {
    chunks_.template bounds16<Squared>(leaf * kChunksPerLeaf, qx, qy, qz, out);
  }

  /// The leaf of the smallest bound within the block of the smallest bound (a cheap first guess of the
  /// leaf holding q's best object).
  std::size_t likely_best_leaf(T qx, T qy, T qz) const {
    alignas(64) T bound[16];
    std::size_t best_block = 0;
    T lowest = std::numeric_limits<T>::infinity();
    for (std::size_t first = 0; first < block_count_; first += 16) {
      blocks_.template bounds16<Squared>(first, qx, qy, qz, bound);
      for (std::size_t k = 0; k < 16; ++k) {
        if (bound[k] < lowest) {
          lowest = bound[k];
          best_block = first + k;
        }
      }
    }
    const std::size_t first_leaf = best_block * kLeavesPerBlock;
    leaves_.template bounds16<Squared>(first_leaf, qx, qy, qz, bound);
    std::size_t best = first_leaf;
    for (std::size_t k = 1; k < 16; ++k) {
      if (bound[k] < bound[best - first_leaf]) best = first_leaf + k;
    }
    return best;
  }

  /// Calls visit(leaf) for every leaf other than skip whose bound passes keep(bound) (and whose block's
  /// bound does), in slot order. keep may change as leaves are visited: the bid scan keeps a bound iff
  /// it is at most the second best so far, which only falls, so every leaf that may hold a better value
  /// is visited whatever the order (no sorting needed).
  template <typename Keep, typename Visit>
  void visit_near_leaves(T qx, T qy, T qz, std::size_t skip, Keep&& keep, Visit&& visit) const {
    alignas(64) T block_bound[16], leaf_bound[16];
    for (std::size_t first = 0; first < block_count_; first += 16) {
      blocks_.template bounds16<Squared>(first, qx, qy, qz, block_bound);
      for (std::size_t k = 0; k < 16 && first + k < block_count_; ++k) {
        if (!keep(block_bound[k])) continue;
        const std::size_t first_leaf = (first + k) * kLeavesPerBlock;
        leaves_.template bounds16<Squared>(first_leaf, qx, qy, qz, leaf_bound);
        for (std::size_t m = 0; m < 16 && first_leaf + m < leaf_count_; ++m) {
          if (first_leaf + m != skip && keep(leaf_bound[m])) visit(first_leaf + m);
        }
      }
    }
  }

 private:
  T chunk_minimum(std::size_t c, const std::vector<T>& price) const {
    T m = std::numeric_limits<T>::infinity();
    for (std::size_t s = c * kChunk; s < (c + 1) * kChunk; ++s) m = std::min(m, price[s]);
    return m;
  }
  static T group_minimum(const PricedBoxes<T>& parts, std::size_t g, std::int32_t per_group, std::size_t count) {
    T m = std::numeric_limits<T>::infinity();
    const std::size_t first = g * static_cast<std::size_t>(per_group);
    for (std::size_t p = first; p < std::min(count, first + static_cast<std::size_t>(per_group)); ++p) m = std::min(m, parts.min_price[p]);
    return m;
  }

  std::size_t chunk_count_ = 0, leaf_count_ = 0, block_count_ = 0;
  PricedBoxes<T> chunks_, leaves_, blocks_;
};

}  // namespace pcdist::metrics::auction
