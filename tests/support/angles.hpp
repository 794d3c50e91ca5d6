#pragma once
/// @file angles.hpp
/// Degrees to radians for the tests' beam tables and sweeps.

#include <numbers>

namespace pcdist::testing {

inline constexpr double kDeg = std::numbers::pi / 180.0;  ///< one degree in radians

}  // namespace pcdist::testing
