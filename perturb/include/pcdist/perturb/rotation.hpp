#pragma once
/// @file rotation.hpp
/// Rotation about the vertical (z) axis (the paper's "rotation" sensitivity curve).

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

/// Where the vertical rotation axis passes.
enum class Pivot {
  centroid,  ///< through the cloud's centroid (mean x, mean y): the patch turns in place
  origin,    ///< through the sensor origin (x = y = 0): the patch moves along its azimuth circle
};

struct RotationOptions {
  double degrees = 0.0;  ///< counter-clockwise seen from +z; any finite value (360 = identity)
  Pivot pivot = Pivot::centroid;
};

/// x' = c + R_z(theta) (x - c), R_z = [[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]], theta = degrees * pi / 180,
/// c = (mean x, mean y, 0) for Pivot::centroid, 0 for Pivot::origin. z is unchanged.
/// @param cloud  N by 3
/// @return N by 3, rows in input order
/// @throws std::invalid_argument on an empty cloud, NaN/Inf or a non-finite angle
/// @note O(N), computed in double; deterministic (no randomness).
Cloud rotate(const Cloud& cloud, const RotationOptions& options);

}  // namespace pcdist::perturb
