#pragma once
/// @file auction_tree_scan.hpp
/// The auction's pruned bid scans over the kd-tree layout of the objects (internal header of
/// auction_emd.cpp; members of Auction, auction_state.hpp): branch and bound over the blocks, leaves and
/// chunks of auction_leaf_bounds.hpp, each chunk scanned with the kernels of auction_bid_scan.hpp, and the
/// AVX-512 variant that keeps the running best and second best in registers. Same bids as the full scan.

#include <cstddef>
#include <cstdint>
#include <limits>

#include "auction_state.hpp"

namespace pcdist::metrics {
namespace {

/// The leaf scanned first: that of the hint slot (the person's last best object), else a guess.
template <typename T, bool Squared>
inline std::size_t Auction<T, Squared>::first_leaf(T qx, T qy, T qz, std::int32_t hint) const {
  return hint >= 0 ? bounds_.leaf_of_slot(hint) : bounds_.likely_best_leaf(qx, qy, qz);
}

/// Best and second best of c + p by branch and bound: a first leaf, then every block, leaf and chunk
/// whose bound is at most the second best so far (LeafBounds::visit_near_leaves), chunks scanned with
/// scan_slots. The same bid as the full scan (groups with bound == second best are scanned, so ties too).
template <typename T, bool Squared>
inline Bid<T> Auction<T, Squared>::tree_scan(T qx, T qy, T qz, std::int32_t hint, ScanTally& tally) {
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
template <typename T, bool Squared>
inline void Auction<T, Squared>::scan_leaf(std::size_t leaf, T qx, T qy, T qz, Bid<T>& bid, ScanTally& tally) {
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
template <typename T, bool Squared>
inline Bid<float> Auction<T, Squared>::tree_scan_avx512(float qx, float qy, float qz, std::int32_t hint, ScanTally& tally) {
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
      const __m512 dx = _mm512_sub_ps(_mm512_loadu_ps(objects_.x.data() + j), bx);
      const __m512 dy = _mm512_sub_ps(_mm512_loadu_ps(objects_.y.data() + j), by);
      const __m512 dz = _mm512_sub_ps(_mm512_loadu_ps(objects_.z.data() + j), bz);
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

}  // namespace
}  // namespace pcdist::metrics
