#pragma once
/// @file outliers.hpp
/// Outlier injection: some points replaced by uniform points in the bounding box.

#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

struct OutlierOptions {
  double fraction = 0.01;  ///< in [0, 1]; round(fraction * N) points are replaced
  std::uint64_t seed = 0;
};

/// Replaces round(fraction * N) rows, chosen uniformly without replacement, by points uniform in the
/// axis-aligned bounding box of the input. The other rows are unchanged; N stays N.
/// @param cloud     N by 3
/// @param replaced  optional: per row, 1 if it was replaced
/// @throws std::invalid_argument on an empty cloud, NaN/Inf or fraction outside [0, 1]
/// @note O(N); deterministic from the seed. A flat box axis (zero extent) stays flat.
Cloud inject_outliers(const Cloud& cloud, const OutlierOptions& options,
                      std::vector<std::uint8_t>* replaced = nullptr);

}  // namespace pcdist::perturb
