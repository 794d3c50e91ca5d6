#pragma once
/// @file perturbation.hpp
/// The sweep registry: every perturbation by name, as a function of one scalar level, so a sensitivity
/// sweep can run "level 0 .. V" for any of them. Level 0 is the identity for every entry.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::perturb {

struct PerturbationInfo {
  std::string name;         ///< CLI spelling: "jitter", "rotation", ...
  std::string level;        ///< what the level is, with its unit ("sigma [m]", "angle [deg]")
  double default_max;       ///< default largest level of a sweep
  double level_limit;       ///< levels must be < this (infinity: no limit)
  bool level_limit_inclusive;  ///< levels may equal level_limit
  /// The response of a sensible metric should grow with the level over [0, monotone_up_to]
  /// (rotation: 180 deg; infinity for the others). Sweeps beyond it report no monotonicity index.
  double monotone_up_to;
  bool needs_rings;         ///< takes per-point ring ids
  std::string description;  ///< one line: how the level maps to the generator's options
};

/// All registered perturbations, in help order.
const std::vector<PerturbationInfo>& perturbations();

/// The entry for `name`. @throws std::invalid_argument "unknown perturbation 'x' (known: ...)"
const PerturbationInfo& perturbation_info(std::string_view name);

/// Applies perturbation `name` at `level` (see PerturbationInfo::description):
///   jitter          jitter({.sigma = level})
///   rotation        rotate({.degrees = level, .pivot = centroid})
///   rotation_origin rotate({.degrees = level, .pivot = origin})
///   translation     translate({.distance = level}), direction uniform on S^2 from the seed
///   scaling         scale({.factor = 1 + level})
///   dropout         dropout({.rate = level})
///   outliers        inject_outliers({.fraction = level})
///   ring_dropout    ring_dropout(rings, {.fraction = level}) (random rings)
///   range_noise     range_noise({.sigma = level}), sensor at the origin
/// @param rings  per-point ring ids, needed (N entries) by ring_dropout only
/// @throws std::invalid_argument for an unknown name, a level out of range, or missing rings
Cloud apply_perturbation(std::string_view name, const Cloud& cloud, double level, std::uint64_t seed,
                         const std::vector<int>& rings = {});

}  // namespace pcdist::perturb
