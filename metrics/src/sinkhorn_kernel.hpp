#pragma once
/// @file sinkhorn_kernel.hpp
/// Private: the streaming soft-min (log-sum-exp over squared distances) at the heart of
/// log-domain Sinkhorn. Costs are computed on the fly; one row lives in a caller-owned buffer.
///
/// Exponents are kept in log2 units: for a row point p and column points q_k with offsets h_k,
///   s_k = log2(e) (h_k - |p - q_k|^2 / eps) = col_k - l |p - q_k|^2,  col_k = log2(e) h_k,  l = log2(e) / eps,
/// so that the exponential is a bare 2^x. The cost stays in difference form: the expansion
/// |p|^2 - 2 <p, q> + |q|^2 would save 4 operations per pair but cancels catastrophically in float
/// for the near pairs that dominate the sums (measured: a marginal-error floor of ~1e-6 instead of
/// < 1e-7 at 4096 points).
/// Everything inside the loops is branch-free so that `#pragma omp simd` vectorises it.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "soa_cloud.hpp"  // CloudView

namespace pcdist::metrics::detail {

/// 2^t for t <= 0 (and small positive t), vectorisable: t = k + r with k = round(t) by the
/// 1.5 x 2^M trick (M = mantissa bits: adding it rounds to an integer, and the integer sits in the
/// low bits of the sum), 2^r on |r| <= 1/2 by a polynomial, times 2^k by adding k to the exponent
/// field. k is clamped at -120 (float) / -1000 (double), so any t below gives a tiny normal number
/// instead of a wrapped exponent (valid while |t| < 2^22 / 2^51, which sinkhorn() guarantees by
/// requiring eps' >= 1e-12). Next to what is summed the clamp is negligible: the two-pass sums contain
/// a term 2^0 = 1, the one-pass sums are >= 2^-56 (sinkhorn.cpp, kMaxExponentDrift).
/// The clamp is an integer max on purpose: a floating-point select is control flow that GCC cannot
/// if-convert inside lane_sum for AVX2 (the loop would stay scalar, ~13x slower).
/// float: degree-6 polynomial, a least-squares fit on Chebyshev nodes made for this file (max
/// relative error 5.2e-9 < float epsilon). double: degree-11 Taylor polynomial of exp(r ln 2),
/// relative error ~1e-15.
[[gnu::always_inline]] inline float exp2_nonpositive(float t) {
  constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23
  const float kf = t + kMagic;
  const float r = t - (kf - kMagic);
  float q = 1.5461447464e-4f;
  q = q * r + 1.3390867351e-3f;
  q = q * r + 9.6180566699e-3f;
  q = q * r + 5.5503571043e-2f;
  q = q * r + 2.4022650922e-1f;
  q = q * r + 6.9314718803e-1f;
  const float p = q * r + 1.0f;
  const std::int32_t k = std::max(std::bit_cast<std::int32_t>(kf) - std::bit_cast<std::int32_t>(kMagic), -120);
  return std::bit_cast<float>(std::bit_cast<std::int32_t>(p) +
                              static_cast<std::int32_t>(static_cast<std::uint32_t>(k) << 23));
}

[[gnu::always_inline]] inline double exp2_nonpositive(double t) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52
  const double kf = t + kMagic;
  const double r = (t - (kf - kMagic)) * std::numbers::ln2;  // exp(r ln 2), |r ln 2| <= 0.35
  double p = 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const std::int64_t k =
      std::max(std::bit_cast<std::int64_t>(kf) - std::bit_cast<std::int64_t>(kMagic), std::int64_t{-1000});
  return std::bit_cast<double>(std::bit_cast<std::int64_t>(p) +
                               static_cast<std::int64_t>(static_cast<std::uint64_t>(k) << 52));
}

/// The column side of one soft-min call: points q_k (normalised, structure of arrays) and
/// col_k = log2(e) h_k.
template <class T>
struct Columns : CloudView<T> {
  const T* col;
};

/// The row side for one point p, with l = log2(e) / eps.
template <class T>
struct Row {
  T x, y, z, l;
};

/// sum_{k < size} term(k) for terms in [0, ~1], vectorised: one T accumulator per SIMD lane (a
/// 512-bit vector's worth), flushed lane by lane into double every kChunk terms, so no lane adds more
/// than kChunk / lanes values before a flush (32 in float, 64 in double); the lanes are summed in
/// double once at the end.
/// (An `omp simd reduction` per chunk would end each chunk with a serial horizontal sum, which
/// measured ~25 % of the one-pass kernel's time.)
inline constexpr long kChunk = 512;

template <class T, class Term>
[[gnu::always_inline]] inline double lane_sum(long size, Term term) {
  constexpr long kLanes = 64 / sizeof(T);
  static_assert(kChunk % kLanes == 0);
  alignas(64) T acc[kLanes] = {};
  alignas(64) double total[kLanes] = {};
  long k = 0;
  for (long k0 = 0; k0 < size - kLanes + 1; k0 = k) {
    const long k1 = std::min(size - kLanes + 1, k0 + kChunk);
    for (; k < k1; k += kLanes) {
#pragma omp simd
      for (long j = 0; j < kLanes; ++j) acc[j] += term(k + j);
    }
#pragma omp simd
    for (long j = 0; j < kLanes; ++j) {
      total[j] += static_cast<double>(acc[j]);
      acc[j] = 0;
    }
  }
  double sum = 0.0;
  for (; k < size; ++k) sum += static_cast<double>(term(k));
  for (long j = 0; j < kLanes; ++j) sum += total[j];
  return sum;
}

/// Fills buf[k] = s_k (log2 units, see the file comment) and returns max_k s_k.
template <class T>
inline T fill_exponents(const Row<T>& p, const Columns<T>& q, T* __restrict buf) {
  T mx = -std::numeric_limits<T>::infinity();
  const T* __restrict qx = q.x;
  const T* __restrict qy = q.y;
  const T* __restrict qz = q.z;
  const T* __restrict col = q.col;
#pragma omp simd reduction(max : mx)
  for (long k = 0; k < q.size; ++k) {
    const T dx = p.x - qx[k];
    const T dy = p.y - qy[k];
    const T dz = p.z - qz[k];
    const T s = col[k] - p.l * (dx * dx + dy * dy + dz * dz);
    buf[k] = s;
    mx = s > mx ? s : mx;
  }
  return mx;
}

/// log2 sum_k 2^(s_k): two passes (the maximum, then the shifted sum), safe for any exponents.
template <class T>
inline double log2_sum_exp2(const Row<T>& p, const Columns<T>& q, T* buf) {
  const T mx = fill_exponents(p, q, buf);
  const T* __restrict b = buf;
  const double sum = lane_sum<T>(q.size, [=](long k) { return exp2_nonpositive(b[k] - mx); });
  return static_cast<double>(mx) + std::log2(sum);
}

/// log2 sum_k 2^(s_k) in one streaming pass, given an upper bound `shift` of the result (terms are
/// 2^(s_k - shift) <= ~1, so nothing overflows and no maximum pass is needed). Returns -infinity
/// when the sum is below 2^-64 (the bound was too loose to trust next to the clamp at 2^-120) or
/// above 2^32 (it was no bound), and the caller falls back to log2_sum_exp2.
template <class T>
inline double log2_sum_exp2_below(const Row<T>& p, const Columns<T>& q, T shift) {
  const T* __restrict qx = q.x;
  const T* __restrict qy = q.y;
  const T* __restrict qz = q.z;
  const T* __restrict col = q.col;
  const double sum = lane_sum<T>(q.size, [=](long k) {
    const T dx = p.x - qx[k];
    const T dy = p.y - qy[k];
    const T dz = p.z - qz[k];
    return exp2_nonpositive((col[k] - shift) - p.l * (dx * dx + dy * dy + dz * dz));
  });
  // A sum below 2^-64 means the bound was too loose to trust next to the clamp; above 2^32 it was
  // not a bound at all (exponents could have wrapped). Both go back to the two-pass kernel.
  if (!(sum >= 0x1p-64 && sum <= 0x1p32)) return -std::numeric_limits<double>::infinity();
  return static_cast<double>(shift) + std::log2(sum);
}

/// Soft-max weighted moments of q seen from p: with w_k = 2^(s_k) / Z (Z normalises the weights
/// to 1), sum_k w_k |p - q_k|^2 and the barycentre sum_k w_k q_k.
struct Moments {
  double cost;
  double bx, by, bz;
};

/// The unnormalised sums behind Moments, accumulated over one or more runs of columns.
struct MomentSums {
  double sum = 0.0, cost = 0.0, bx = 0.0, by = 0.0, bz = 0.0;
  [[nodiscard]] Moments moments() const { return {cost / sum, bx / sum, by / sum, bz / sum}; }
};

/// Adds the run of `len` columns (coordinates qx, qy, qz; exponents b, log2 units, at most mx) seen
/// from p: weights 2^(b_k - mx), in chunks of kChunk summed in T and carried in double.
template <class T>
inline void add_moments(const Row<T>& p, const T* __restrict qx, const T* __restrict qy, const T* __restrict qz,
                        const T* __restrict b, long len, T mx, MomentSums& acc) {
  for (long k0 = 0; k0 < len; k0 += kChunk) {
    const long k1 = std::min(len, k0 + kChunk);
    T s = 0, c = 0, sx = 0, sy = 0, sz = 0;
#pragma omp simd reduction(+ : s, c, sx, sy, sz)
    for (long k = k0; k < k1; ++k) {
      const T w = exp2_nonpositive(b[k] - mx);
      const T dx = p.x - qx[k];
      const T dy = p.y - qy[k];
      const T dz = p.z - qz[k];
      s += w;
      c += w * (dx * dx + dy * dy + dz * dz);
      sx += w * qx[k];
      sy += w * qy[k];
      sz += w * qz[k];
    }
    acc.sum += static_cast<double>(s);
    acc.cost += static_cast<double>(c);
    acc.bx += static_cast<double>(sx);
    acc.by += static_cast<double>(sy);
    acc.bz += static_cast<double>(sz);
  }
}

/// Moments of every column of q seen from p (the dense plan row); buf holds q.size exponents.
template <class T>
inline Moments soft_moments(const Row<T>& p, const Columns<T>& q, T* buf) {
  const T mx = fill_exponents(p, q, buf);
  MomentSums acc;
  add_moments(p, q.x, q.y, q.z, buf, q.size, mx, acc);
  return acc.moments();
}

/// col_k = log2(e) pot_k / eps: the column offsets of the exponents; with the log2 weights of the columns,
/// col_k + log2 w_k (the weights enter the kernel as a column factor; null: uniform, a constant left out).
template <class T>
std::vector<T> column_offsets(const std::vector<double>& pot, double eps, const std::vector<double>* log2_weights = nullptr) {
  std::vector<T> col(pot.size());
  const double l = std::numbers::log2e / eps;
  if (log2_weights == nullptr) {
    for (std::size_t k = 0; k < pot.size(); ++k) col[k] = static_cast<T>(l * pot[k]);
  } else {
    for (std::size_t k = 0; k < pot.size(); ++k) col[k] = static_cast<T>(l * pot[k] + (*log2_weights)[k]);
  }
  return col;
}

}  // namespace pcdist::metrics::detail
