#pragma once
/// @file range_noise.hpp
/// Anisotropic range noise: each point moves along its sensor ray, as a lidar's range error does.

#include <cstdint>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

struct RangeNoiseOptions {
  double sigma = 0.02;                                   ///< range standard deviation, cloud units; >= 0
  double clip_sigmas = 0.0;                              ///< > 0: clamp |e| <= k sigma; 0: no clip
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      ///< the sensor position (KITTI frame: 0)
  std::uint64_t seed = 0;
};

/// x' = o + (x - o) (1 + e / |x - o|), e ~ N(0, sigma^2) per point: range r -> r + e, direction kept.
/// A point at the origin (r = 0) is left unchanged. If e < -r the point passes through the sensor
/// (r' = r + e < 0) — unavoidable with Gaussian noise; clip to avoid it.
/// @param cloud  N by 3
/// @throws std::invalid_argument on an empty cloud, NaN/Inf, sigma < 0, clip_sigmas < 0 or a non-finite origin
/// @note O(N); deterministic from the seed. The displacement is exactly radial (tangential part 0
///   up to float rounding).
Cloud range_noise(const Cloud& cloud, const RangeNoiseOptions& options = {});

}  // namespace pcdist::perturb
