#pragma once
/// @file soa_cloud.hpp
/// Private: a cloud as structure of arrays in centred (and scaled) coordinates, the one copy that the
/// solvers streaming coordinates read (Sinkhorn, the auction, exact EMD), and its read-only view.
/// The coordinates are T((c - centre) * scale) computed in double: one subtraction and one product
/// (no multiply-add to contract), so they are the same under any -ffp-contract and on every CPU.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::metrics::detail {

/// A cloud's coordinate columns (a view), as both Sinkhorn solvers read it.
template <class T>
struct CloudView {
  const T* x;
  const T* y;
  const T* z;
  long size;
};

/// Coordinate columns x, y, z of a cloud, centred on `centre` and scaled by `scale`.
template <class T>
struct SoaCloud {
  std::vector<T> x, y, z;

  SoaCloud() = default;
  /// The rows of `c` (all in order, or those of `rows` in that order), then `fill` up to `padded`
  /// entries (no padding when padded is at most the row count).
  SoaCloud(const Cloud& c, const double centre[3], double scale = 1.0, const std::vector<std::int32_t>& rows = {},
           std::size_t padded = 0, T fill = T(0)) {
    const std::size_t n = rows.empty() ? static_cast<std::size_t>(c.rows()) : rows.size();
    const std::size_t size = padded > n ? padded : n;
    x.assign(size, fill);
    y.assign(size, fill);
    z.assign(size, fill);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Index r = rows.empty() ? static_cast<Eigen::Index>(i) : rows[i];
      x[i] = static_cast<T>((static_cast<double>(c(r, 0)) - centre[0]) * scale);
      y[i] = static_cast<T>((static_cast<double>(c(r, 1)) - centre[1]) * scale);
      z[i] = static_cast<T>((static_cast<double>(c(r, 2)) - centre[2]) * scale);
    }
  }

  [[nodiscard]] std::size_t size() const { return x.size(); }
  [[nodiscard]] CloudView<T> view() const { return {x.data(), y.data(), z.data(), static_cast<long>(x.size())}; }
};

}  // namespace pcdist::metrics::detail
