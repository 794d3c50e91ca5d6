#pragma once
/// @file translation.hpp
/// Rigid translation by a fixed distance.

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

struct TranslationOptions {
  double distance = 0.0;                    ///< length of the shift, cloud units; >= 0
  std::optional<Eigen::Vector3d> direction; ///< shift direction (normalised here); unset: uniform on S^2 from the seed
  std::uint64_t seed = 0;
};

/// x' = x + distance * u, u = direction / |direction| or a seeded uniform unit vector.
/// @param cloud  N by 3
/// @throws std::invalid_argument on an empty cloud, NaN/Inf, distance < 0 or a zero/non-finite direction
/// @note O(N); deterministic from the seed.
Cloud translate(const Cloud& cloud, const TranslationOptions& options);

}  // namespace pcdist::perturb
