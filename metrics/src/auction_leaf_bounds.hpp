#pragma once
/// @file auction_leaf_bounds.hpp
/// Lower bounds of an auction bid's values c(q, y_j) + p_j over groups of objects, for the branch and
/// bound of auction_emd.cpp's bid scan (internal header).
///
/// The objects live in slots grouped into kd-tree leaves (consecutive slot ranges); consecutive leaves
/// are grouped into blocks of kLeavesPerBlock (a subtree of the kd-tree, so a compact region). For a box
/// B with minimum price m_B, every object j in it has
///   c(q, y_j) + p_j >= bound(q, B) = (dist(q, B) [squared for the squared cost] + m_B) (1 - 64 u),
/// u the unit roundoff of T (the shrink absorbs the rounding of the bound itself). candidates() returns
/// the leaves whose bound is at most a cut (the second best value found so far), in increasing order of
/// bound: the bid scan visits them in that order and stops at the first bound above its running second
/// best, which gives exactly the bid of a full scan. Blocks make one query O(#blocks + 16 #near blocks)
/// instead of O(#leaves): at 131072 points, 2048 leaves in 128 blocks.

#include <algorithm>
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
// _mm512_max_ps; a false positive), as auction_emd.cpp notes
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace pcdist::metrics::auction {

/// A leaf and its lower bound.
template <typename T>
struct LeafCandidate {
  T bound;
  std::int32_t leaf;
};

/// Axis-aligned boxes with a minimum price each, structure of arrays, padded to a multiple of 16 with
/// boxes of minimum price +inf (bound +inf).
template <typename T>
struct PricedBoxes {
  std::vector<T> lo[3], hi[3], min_price;

  std::size_t padded_size() const { return min_price.size(); }

  void push(const T* box_lo, const T* box_hi, T price) {
    for (int k = 0; k < 3; ++k) {
      lo[k].push_back(box_lo[k]);
      hi[k].push_back(box_hi[k]);
    }
    min_price.push_back(price);
  }

  void pad() {
    const std::size_t size = (min_price.size() + 15) / 16 * 16;
    for (int k = 0; k < 3; ++k) {
      lo[k].resize(size, T(0));
      hi[k].resize(size, T(0));
    }
    min_price.resize(size, std::numeric_limits<T>::infinity());
  }

  /// out[k] = bound(q, box first + k) for k < 16 (first a multiple of 16).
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
      for (std::size_t h = 0; h < 16; h += 8) {
        const std::size_t b = first + h;
        const auto gap = [&](int k, float q) {
          const __m256 v = _mm256_set1_ps(q);
          return _mm256_max_ps(zero, _mm256_max_ps(_mm256_sub_ps(_mm256_loadu_ps(&lo[k][b]), v),
                                                   _mm256_sub_ps(v, _mm256_loadu_ps(&hi[k][b]))));
        };
        const __m256 gx = gap(0, qx), gy = gap(1, qy), gz = gap(2, qz);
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

/// The leaves and blocks over the object slots, with their minimum prices kept current.
template <typename T, bool Squared>
class LeafBounds {
 public:
  static constexpr std::size_t kLeavesPerBlock = 16;

  /// Appends the leaf of slots [begin, end) with bounding box [lo, hi] (call in slot order).
  void add_leaf(std::int32_t begin, std::int32_t end, const T* lo, const T* hi) {
    begin_.push_back(begin);
    end_.push_back(end);
    leaves_.push(lo, hi, T(0));
  }

  /// After the last add_leaf: pads the leaves, builds the blocks and the slot -> leaf map.
  void finish(std::size_t slot_count) {
    const std::size_t count = begin_.size();
    leaf_of_slot_.assign(slot_count, 0);
    for (std::size_t l = 0; l < count; ++l)
      for (std::int32_t s = begin_[l]; s < end_[l]; ++s) leaf_of_slot_[static_cast<std::size_t>(s)] = static_cast<std::int32_t>(l);
    leaves_.pad();
    for (std::size_t first = 0; first < count; first += kLeavesPerBlock) {
      T lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::numeric_limits<T>::infinity();
        hi[k] = -lo[k];
      }
      for (std::size_t l = first; l < std::min(count, first + kLeavesPerBlock); ++l) {
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], leaves_.lo[k][l]);
          hi[k] = std::max(hi[k], leaves_.hi[k][l]);
        }
      }
      blocks_.push(lo, hi, T(0));
    }
    block_count_ = blocks_.padded_size();
    blocks_.pad();
  }

  std::size_t leaf_count() const { return begin_.size(); }
  std::int32_t begin(std::size_t leaf) const { return begin_[leaf]; }
  std::int32_t end(std::size_t leaf) const { return end_[leaf]; }
  std::size_t leaf_of_slot(std::int32_t slot) const {
    return static_cast<std::size_t>(leaf_of_slot_[static_cast<std::size_t>(slot)]);
  }

  /// Recomputes every minimum price from price (indexed by slot; padding slots +inf).
  void refresh(const std::vector<T>& price) {
    for (std::size_t l = 0; l < leaf_count(); ++l) leaves_.min_price[l] = leaf_minimum(l, price);
    for (std::size_t b = 0; b < block_count_; ++b) blocks_.min_price[b] = block_minimum(b);
  }

  /// The price of slot rose from old_price (prices only rise): a minimum changes only if it was it.
  void raised(std::int32_t slot, T old_price, const std::vector<T>& price) {
    const std::size_t l = leaf_of_slot(slot);
    if (old_price > leaves_.min_price[l]) return;
    leaves_.min_price[l] = leaf_minimum(l, price);
    const std::size_t b = l / kLeavesPerBlock;
    if (old_price > blocks_.min_price[b]) return;
    blocks_.min_price[b] = block_minimum(b);
  }

  /// The leaf of the smallest bound within the block of the smallest bound (a cheap first guess of the
  /// leaf holding q's best object).
  std::size_t likely_best_leaf(T qx, T qy, T qz) const {
    alignas(64) T bound[16];
    std::size_t best_block = 0;
    T lowest = std::numeric_limits<T>::infinity();
    for (std::size_t first = 0; first < blocks_.padded_size(); first += 16) {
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

  /// The leaves other than skip whose bound is at most cut, by increasing bound (the lower leaf first on
  /// ties). Valid until the next call.
  const std::vector<LeafCandidate<T>>& candidates(T qx, T qy, T qz, T cut, std::size_t skip) {
    candidates_.clear();
    alignas(64) T block_bound[16], leaf_bound[16];
    for (std::size_t first = 0; first < blocks_.padded_size(); first += 16) {
      blocks_.template bounds16<Squared>(first, qx, qy, qz, block_bound);
      for (std::size_t k = 0; k < 16; ++k) {
        if (!(block_bound[k] <= cut) || first + k >= block_count_) continue;
        const std::size_t first_leaf = (first + k) * kLeavesPerBlock;
        leaves_.template bounds16<Squared>(first_leaf, qx, qy, qz, leaf_bound);
        for (std::size_t m = 0; m < 16; ++m) {
          if (leaf_bound[m] <= cut && first_leaf + m != skip && first_leaf + m < leaf_count()) {
            candidates_.push_back({leaf_bound[m], static_cast<std::int32_t>(first_leaf + m)});
          }
        }
      }
    }
    std::sort(candidates_.begin(), candidates_.end(), [](const LeafCandidate<T>& a, const LeafCandidate<T>& b) {
      return a.bound < b.bound || (a.bound == b.bound && a.leaf < b.leaf);
    });
    return candidates_;
  }

 private:
  T leaf_minimum(std::size_t l, const std::vector<T>& price) const {
    T m = std::numeric_limits<T>::infinity();
    for (std::int32_t s = begin_[l]; s < end_[l]; ++s) m = std::min(m, price[static_cast<std::size_t>(s)]);
    return m;
  }
  T block_minimum(std::size_t b) const {
    T m = std::numeric_limits<T>::infinity();
    const std::size_t first = b * kLeavesPerBlock;
    for (std::size_t l = first; l < std::min(leaf_count(), first + kLeavesPerBlock); ++l) m = std::min(m, leaves_.min_price[l]);
    return m;
  }

  std::vector<std::int32_t> begin_, end_, leaf_of_slot_;
  std::size_t block_count_ = 0;  ///< blocks before padding
  PricedBoxes<T> leaves_, blocks_;
  std::vector<LeafCandidate<T>> candidates_;
};

}  // namespace pcdist::metrics::auction
