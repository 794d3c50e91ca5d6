#pragma once
// Portable SIMD lanes through the GCC/Clang vector extensions (element-wise operators, no intrinsics):
// Lanes<T, W> of any width; FloatLanes / IntLanes are 8 floats / int32, one AVX register (the compiler
// splits them on narrower targets). 16 lanes on AVX-512 builds measured no faster for the Chamfer pass
// (2.84 vs 2.67 ms at 4096 points, one thread), so it uses 8. Used by the brute-force nearest-neighbour
// pass, the early-break Hausdorff search and the auction's bid kernel (auction_bid_scan.hpp).

#include <cstdint>
#include <limits>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics::simd {

/// W lanes of T as one vector (W sizeof(T) bytes: 32 for an AVX register, 64 for AVX-512).
template <typename T, int W>
struct LanesOf {
  using type [[gnu::vector_size(sizeof(T) * W)]] = T;
};
template <typename T, int W>
using Lanes = typename LanesOf<T, W>::type;

inline constexpr int kLanes = 8;
using FloatLanes = Lanes<float, kLanes>;
using IntLanes = Lanes<std::int32_t, kLanes>;

/// The lanes V at p (no alignment needed).
template <class V, typename T>
V load_lanes(const T* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
/// Every lane of V equal to `value` (value - 0 keeps the sign of a zero).
template <class V, typename T>
V broadcast_lanes(T value) {
  return value - V{};
}

inline FloatLanes load(const float* p) {
  FloatLanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline IntLanes load(const std::int32_t* p) {
  IntLanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class V, class T>
void store(T* p, const V& v) {
  __builtin_memcpy(p, &v, sizeof v);
}
inline FloatLanes broadcast(float v) { return v - FloatLanes{}; }
inline IntLanes broadcast(std::int32_t v) { return v - IntLanes{}; }

/// A cloud as structure of arrays, padded to a multiple of kLanes with far-away points (1e18: their
/// squared distance to any real point is inf in float, never a nearest neighbour).
struct PaddedColumns {
  std::vector<float> x, y, z;
  /// Rows of `c` in the order `rows` (all rows in order when empty).
  explicit PaddedColumns(const Cloud& c, const std::vector<std::int32_t>& rows = {}) {
    const auto n = rows.empty() ? c.rows() : static_cast<Eigen::Index>(rows.size());
    const Eigen::Index padded = (n + kLanes - 1) / kLanes * kLanes;
    x.assign(padded, 1e18f);
    y.assign(padded, 1e18f);
    z.assign(padded, 1e18f);
    for (Eigen::Index j = 0; j < n; ++j) {
      const Eigen::Index r = rows.empty() ? j : rows[j];
      x[j] = c(r, 0);
      y[j] = c(r, 1);
      z[j] = c(r, 2);
    }
  }
  [[nodiscard]] Eigen::Index size() const { return static_cast<Eigen::Index>(x.size()); }
};

/// Squared float distances from (px, py, pz) to the kLanes columns starting at j.
inline FloatLanes squared_distances(const FloatLanes& px, const FloatLanes& py, const FloatLanes& pz, const PaddedColumns& cols,
                                    Eigen::Index j) {
  const FloatLanes dx = px - load(&cols.x[j]), dy = py - load(&cols.y[j]), dz = pz - load(&cols.z[j]);
  return dx * dx + dy * dy + dz * dz;
}

/// The smallest lane.
inline float min_lane(FloatLanes v) {
  float m = v[0];
  for (int l = 1; l < kLanes; ++l) m = v[l] < m ? v[l] : m;
  return m;
}

}  // namespace pcdist::metrics::simd
