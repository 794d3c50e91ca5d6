#pragma once
/// @file resampling.hpp
/// What the removal perturbations (dropout, ring dropout) report, and how they refill to N points.
///
/// Refill rule (so that equal-size metrics, EMD and SGW, still apply): the removed points' slots are
/// kept and each is filled with a copy of a survivor chosen uniformly at random (with replacement),
/// plus N(0, s^2) jitter per coordinate, s = refill_relative_jitter * (bounding-box diagonal of the
/// input). Survivors stay in their original rows unchanged. The output therefore has the input's size,
/// the survivors' support, and duplicated density where survivors were picked; nothing is placed where
/// the removed points were.

#include <cstdint>
#include <vector>

namespace pcdist::perturb {

/// Default refill jitter: 1e-4 of the bounding-box diagonal (1 mm on a 10 m patch).
inline constexpr double kDefaultRefillRelativeJitter = 1e-4;

/// Where each output row came from.
struct ResampleReport {
  std::vector<std::uint8_t> removed;  ///< per input row: 1 if it was removed (its slot refilled)
  std::vector<std::int32_t> source;   ///< per output row: the input row it is (a survivor) or copies (a refill)
  std::int64_t removed_count = 0;
};

}  // namespace pcdist::perturb
