#pragma once
// Shared machinery of the sliced metrics (SWD, SGW): directions and sorted 1D projections.

#include <cstdint>
#include <string_view>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::metrics::detail {

/// The explicit directions if given (checked: finite, unit norm within 1e-6), otherwise
/// random_directions(projections, seed). Throws std::invalid_argument naming `function`.
Directions resolve_directions(const Directions& given, int projections, std::uint64_t seed,
                              std::string_view function);

/// The spec options both sliced metrics share: "projections" (L, default 100) and "seed".
OptionSpec projections_option();
OptionSpec seed_option();

/// A cloud projected on one direction and argsorted: value[order[0]] <= value[order[1]] <= ...
/// Buffers are reused across calls, one instance per thread.
struct SortedProjection {
  std::vector<double> value;        ///< x_i . theta in double, input order
  std::vector<std::uint32_t> order;  ///< sorting permutation (sorted on float32 keys)
  std::vector<float> key;
  std::vector<std::uint64_t> scratch;

  void compute(const Cloud& cloud, const double* theta);
  [[nodiscard]] double sorted(std::size_t rank) const { return value[order[rank]]; }
};

}  // namespace pcdist::metrics::detail
