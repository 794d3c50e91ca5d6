#pragma once
/// @file auction_bid_scan.hpp
/// The bid kernels of the auction (auction_emd.cpp; internal header): best and second best of
///   v_j = c(q, y_j) + p_j,  c = ||q - y_j|| or ||q - y_j||^2,
/// over a run of object slots (structure of arrays yx, yy, yz, p; padding slots have p = +inf).
///
/// Every kernel computes v_j bit for bit alike: d^2 = (dx^2 + dy^2) + dz^2 without fused multiply-adds
/// (the auction's sources are built with -ffp-contract=off, metrics/CMakeLists.txt), a correctly
/// rounded sqrt, then + p_j; ties go to the lowest slot. So the scalar kernel, the vector kernel on
/// any lane count and the AVX-512 tree scan (auction_tree_scan.hpp) return identical bids, and the auction
/// the same assignment on every CPU. Every file that includes this header is built with the same
/// floating-point options (metrics/CMakeLists.txt, tests/CMakeLists.txt): these inline kernels must be
/// one definition wherever the linker takes them from.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "simd_lanes.hpp"

#ifdef __AVX2__
#include <immintrin.h>
#define PCDIST_AUCTION_AVX2 1
#endif
#ifdef __AVX512F__
// gcc 12 warns about the undefined upper halves inside its own AVX-512 headers (a false positive)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace pcdist::metrics::auction {

/// A person's bid: its best object and the two smallest values.
template <typename T>
struct Bid {
  std::int32_t j = -1;  ///< best object (slot)
  T w1;                 ///< best value c_ij + p_j
  T w2;                 ///< second best value (+inf if there is none)
};

/// Work of the pruned scans (per thread, summed at a phase end): queries and slots read.
struct ScanTally {
  std::int64_t scanned = 0, queries = 0;
  ScanTally& operator+=(const ScanTally& o) {
    scanned += o.scanned;
    queries += o.queries;
    return *this;
  }
};

/// c(q, y) from the coordinate differences: (dx^2 + dy^2) + dz^2, its sqrt unless Squared.
template <typename T, bool Squared>
T pair_cost(T dx, T dy, T dz) {
  const T d2 = dx * dx + dy * dy + dz * dz;
  return Squared ? d2 : std::sqrt(d2);
}

/// The portable kernel: one slot at a time over [0, count).
template <typename T, bool Squared>
Bid<T> scan_scalar(const T* yx, const T* yy, const T* yz, const T* p, std::int32_t count, T qx, T qy, T qz) {
  T best = std::numeric_limits<T>::infinity();
  T second = best;
  std::int32_t arg = 0;
  for (std::int32_t j = 0; j < count; ++j) {
    const T v = pair_cost<T, Squared>(yx[j] - qx, yy[j] - qy, yz[j] - qz) + p[j];
    if (v < best) {
      second = best;
      best = v;
      arg = j;
    } else if (v < second) {
      second = v;
    }
  }
  return {arg, best, second};
}

/// Folds the bid of a further group of objects into `into` (a lower slot wins a tie, as in one scan).
template <typename T>
void merge_bid(Bid<T>& into, const Bid<T>& more) {
  if (more.w1 < into.w1 || (more.w1 == into.w1 && more.j < into.j)) {
    into.w2 = std::min({into.w1, into.w2, more.w2});
    into.w1 = more.w1;
    into.j = more.j;
  } else {
    into.w2 = std::min(into.w2, more.w1);
  }
}

/// The bid of per-lane bests, seconds and best slots: the smallest best (lowest slot on a tie), and
/// the smallest of the other lanes' bests and every lane's second.
template <typename T, typename Slot>
Bid<T> reduce_lanes(const T* best, const T* second, const Slot* arg, int lanes) {
  int l = 0;
  for (int k = 1; k < lanes; ++k) {
    if (best[k] < best[l] || (best[k] == best[l] && arg[k] < arg[l])) l = k;
  }
  T w2 = std::numeric_limits<T>::infinity();
  for (int k = 0; k < lanes; ++k) {
    w2 = std::min(w2, second[k]);
    if (k != l) w2 = std::min(w2, best[k]);
  }
  return {static_cast<std::int32_t>(arg[l]), best[l], w2};
}

/// Element-wise a < b ? a : b and a > b ? a : b (the operand order of the SSE/AVX min and max).
template <class V>
V min_lanes(V a, V b) {
  return a < b ? a : b;
}
template <class V>
V max_lanes(V a, V b) {
  return a > b ? a : b;
}

/// Element-wise correctly rounded sqrt.
template <class V>
V sqrt_lanes(V v) {
  using T = std::remove_cvref_t<decltype(v[0])>;
#ifdef __AVX512F__
  if constexpr (sizeof(V) == 64 && std::is_same_v<T, float>) return (V)_mm512_sqrt_ps((__m512)v);
  if constexpr (sizeof(V) == 64 && std::is_same_v<T, double>) return (V)_mm512_sqrt_pd((__m512d)v);
#endif
#ifdef __AVX__
  if constexpr (sizeof(V) == 32 && std::is_same_v<T, float>) return (V)_mm256_sqrt_ps((__m256)v);
  if constexpr (sizeof(V) == 32 && std::is_same_v<T, double>) return (V)_mm256_sqrt_pd((__m256d)v);
#endif
  for (std::size_t l = 0; l < sizeof(V) / sizeof(T); ++l) v[l] = std::sqrt(v[l]);
  return v;
}

/// The vector kernel over W lanes of T (simd::Lanes), two vectors per step; count is a multiple of
/// 2 W. Each lane keeps its best, second and best slot (slots as integers of T's width, so that the
/// select on `v < best` is one blend); reduce_lanes merges them.
template <typename T, int W, bool Squared>
Bid<T> scan_lanes(const T* yx, const T* yy, const T* yz, const T* p, std::int32_t count, T qx, T qy, T qz) {
  using Slot = std::conditional_t<sizeof(T) == 4, std::int32_t, std::int64_t>;
  using V = simd::Lanes<T, W>;
  using S = simd::Lanes<Slot, W>;
  const V bx = simd::broadcast_lanes<V>(qx), by = simd::broadcast_lanes<V>(qy), bz = simd::broadcast_lanes<V>(qz);
  const V inf = simd::broadcast_lanes<V>(std::numeric_limits<T>::infinity());
  V best0 = inf, best1 = inf, sec0 = inf, sec1 = inf;
  S arg0{}, arg1{};
  S idx0{}, idx1{};
  for (int l = 0; l < W; ++l) {
    idx0[l] = l;
    idx1[l] = l + W;
  }
  const S step = simd::broadcast_lanes<S>(Slot{2 * W});
  const auto value = [&](std::int32_t j) {
    const V dx = simd::load_lanes<V>(yx + j) - bx, dy = simd::load_lanes<V>(yy + j) - by,
            dz = simd::load_lanes<V>(yz + j) - bz;
    const V d2 = dx * dx + dy * dy + dz * dz;
    if constexpr (Squared) {
      return d2 + simd::load_lanes<V>(p + j);
    } else {
      return sqrt_lanes(d2) + simd::load_lanes<V>(p + j);
    }
  };
  for (std::int32_t j = 0; j < count; j += 2 * W) {
    const V v0 = value(j), v1 = value(j + W);
    const S lt0 = v0 < best0, lt1 = v1 < best1;
    sec0 = min_lanes(sec0, max_lanes(best0, v0));
    sec1 = min_lanes(sec1, max_lanes(best1, v1));
    best0 = min_lanes(best0, v0);
    best1 = min_lanes(best1, v1);
    arg0 = lt0 ? idx0 : arg0;
    arg1 = lt1 ? idx1 : arg1;
    idx0 += step;
    idx1 += step;
  }
  alignas(64) T b[2 * W], s[2 * W];
  alignas(64) Slot a[2 * W];
  simd::store(b, best0);
  simd::store(b + W, best1);
  simd::store(s, sec0);
  simd::store(s + W, sec1);
  simd::store(a, arg0);
  simd::store(a + W, arg1);
  return reduce_lanes<T>(b, s, a, 2 * W);
}

#ifdef __AVX512F__
inline constexpr bool kHasAvx512 = true;
#else
inline constexpr bool kHasAvx512 = false;
#endif

/// Lanes of the vector kernel: one 256-bit register (8 floats, 4 doubles), 16 floats on AVX-512.
template <typename T>
inline constexpr int kScanLanes = (kHasAvx512 && std::is_same_v<T, float> ? 64 : 32) / static_cast<int>(sizeof(T));

/// The bid over slots [0, count) of the given columns (count a multiple of 16): the vector kernel when
/// there is AVX2 (16 float lanes only where count is a multiple of 32, else 8), else the scalar one.
template <typename T, bool Squared>
Bid<T> scan_run(const T* yx, const T* yy, const T* yz, const T* p, std::int32_t count, T qx, T qy, T qz, bool scalar) {
#ifdef PCDIST_AUCTION_AVX2
  if (!scalar) {
    constexpr int W = kScanLanes<T>;
    if (count % (2 * W) == 0) return scan_lanes<T, W, Squared>(yx, yy, yz, p, count, qx, qy, qz);
    if constexpr (W > 8) return scan_lanes<T, W / 2, Squared>(yx, yy, yz, p, count, qx, qy, qz);
  }
#endif
  (void)scalar;
  return scan_scalar<T, Squared>(yx, yy, yz, p, count, qx, qy, qz);
}

}  // namespace pcdist::metrics::auction
