#pragma once
/// @file sinkhorn_kernel.hpp
/// Private: the streaming soft-min (log-sum-exp over squared distances) at the heart of
/// log-domain Sinkhorn. Costs are computed on the fly; one row lives in a caller-owned buffer.
/// Everything here is branch-free inside the loops so that `#pragma omp simd` vectorises it
/// (AVX-512 / AVX2 with -march=native).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace pcdist::metrics::detail {

/// exp(t) for t <= 0, vectorisable (Cody-Waite range reduction, polynomial, 2^k by exponent
/// arithmetic). t is clamped at -80 (float) / -700 (double): below that the true value is
/// negligible next to the exp(0) = 1 term every log-sum-exp here contains, and the clamp keeps
/// results normal (subnormal numbers are microcode-slow).
/// float: Cephes expf polynomial, ~1 ulp on [-87, 0]. double: Taylor degree 10 on
/// |r| <= ln2/2, relative error ~1e-13 (far below the float cost noise it is combined with).
[[gnu::always_inline]] inline float exp_nonpositive(float t) {
  t = std::max(t, -80.0f);
  const float magic = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
  const float k = (t * 1.44269504088896341f + magic) - magic;
  float r = t - k * 0.693359375f;
  r = r - k * -2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = p * r * r + r + 1.0f;
  const auto e = static_cast<std::int32_t>(k);
  return std::bit_cast<float>(std::bit_cast<std::int32_t>(p) + e * (1 << 23));
}

[[gnu::always_inline]] inline double exp_nonpositive(double t) {
  t = std::max(t, -700.0);
  const double magic = 6755399441055744.0;  // 1.5 * 2^52
  const double k = (t * 1.4426950408889634 + magic) - magic;
  double r = t - k * 6.93147180369123816490e-01;
  r = r - k * 1.90821492927058770002e-10;
  double p = 1.0 / 3628800.0;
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
  const auto e = static_cast<std::int64_t>(k);
  return std::bit_cast<double>(std::bit_cast<std::int64_t>(p) + e * (std::int64_t{1} << 52));
}

/// A cloud in structure-of-arrays form (normalised coordinates), scalar type T.
template <class T>
struct Points {
  const T* x;
  const T* y;
  const T* z;
  long size;
};

/// Fills buf[k] = h[k] - |p - q_k|^2 * inv_eps and returns max_k buf[k].
template <class T>
inline T fill_exponents(T px, T py, T pz, const Points<T>& q, const T* __restrict h, T inv_eps,
                        T* __restrict buf) {
  T mx = -std::numeric_limits<T>::infinity();
  const T* __restrict qx = q.x;
  const T* __restrict qy = q.y;
  const T* __restrict qz = q.z;
#pragma omp simd reduction(max : mx)
  for (long k = 0; k < q.size; ++k) {
    const T dx = px - qx[k];
    const T dy = py - qy[k];
    const T dz = pz - qz[k];
    const T s = h[k] - (dx * dx + dy * dy + dz * dz) * inv_eps;
    buf[k] = s;
    mx = s > mx ? s : mx;
  }
  return mx;
}

/// Exponentials are summed in T over chunks of this many terms (SIMD lanes each add a few dozen
/// values in [0, 1]), the chunk sums in double: mixed float/double reductions do not vectorise.
inline constexpr long kChunk = 512;

/// log sum_k exp(h[k] - |p - q_k|^2 inv_eps), exponentials in T, their sum in double.
template <class T>
inline double log_sum_exp(T px, T py, T pz, const Points<T>& q, const T* h, T inv_eps, T* buf) {
  const T mx = fill_exponents(px, py, pz, q, h, inv_eps, buf);
  double sum = 0.0;
  const T* __restrict b = buf;
  for (long k0 = 0; k0 < q.size; k0 += kChunk) {
    const long k1 = std::min(q.size, k0 + kChunk);
    T part = 0;
#pragma omp simd reduction(+ : part)
    for (long k = k0; k < k1; ++k) part += exp_nonpositive(b[k] - mx);
    sum += static_cast<double>(part);
  }
  return static_cast<double>(mx) + std::log(sum);
}

/// Soft-max weighted moments of q seen from p: with w_k = exp(h[k] - |p - q_k|^2 inv_eps) / Z
/// (Z normalises the weights to 1), returns sum_k w_k |p - q_k|^2 and the barycentre sum_k w_k q_k.
struct Moments {
  double cost;
  double bx, by, bz;
};

template <class T>
inline Moments soft_moments(T px, T py, T pz, const Points<T>& q, const T* h, T inv_eps, T* buf) {
  const T mx = fill_exponents(px, py, pz, q, h, inv_eps, buf);
  double sum = 0.0, cost = 0.0, bx = 0.0, by = 0.0, bz = 0.0;
  const T* __restrict b = buf;
  const T* __restrict qx = q.x;
  const T* __restrict qy = q.y;
  const T* __restrict qz = q.z;
  for (long k0 = 0; k0 < q.size; k0 += kChunk) {
    const long k1 = std::min(q.size, k0 + kChunk);
    T s = 0, c = 0, sx = 0, sy = 0, sz = 0;
#pragma omp simd reduction(+ : s, c, sx, sy, sz)
    for (long k = k0; k < k1; ++k) {
      const T w = exp_nonpositive(b[k] - mx);
      const T dx = px - qx[k];
      const T dy = py - qy[k];
      const T dz = pz - qz[k];
      s += w;
      c += w * (dx * dx + dy * dy + dz * dz);
      sx += w * qx[k];
      sy += w * qy[k];
      sz += w * qz[k];
    }
    sum += static_cast<double>(s);
    cost += static_cast<double>(c);
    bx += static_cast<double>(sx);
    by += static_cast<double>(sy);
    bz += static_cast<double>(sz);
  }
  return {cost / sum, bx / sum, by / sum, bz / sum};
}

}  // namespace pcdist::metrics::detail
