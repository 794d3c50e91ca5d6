#pragma once
/// @file input_normalizer.hpp
/// The one normalisation of the upsampler: a patch enters the network as (p - centre) / scale, where centre
/// and scale come from the network's INPUT points only (their centroid and radius). `upsample train`, `eval`
/// and `run` all build it here, so the network never sees where the ground truth is: the target of a training
/// or evaluation pair is mapped with its input's normaliser, and predictions are mapped back to metres with it.
/// Torch-free.

#include <Eigen/Core>

#include "pcdist/cloud.hpp"

namespace pcdist::upsampler {

/// The smallest scale a normaliser uses, in the input's units (metres for lidar): 1 mm. An input whose
/// radius is below it has no shape to normalise (its points coincide to far below lidar range noise, about
/// 2 cm); dividing by that radius would blow float32 rounding of the coordinates (8 um at 80 m) up to unit
/// size, and a radius of 0 would divide by zero. Clamped, such a patch stays within the unit ball, near 0.
inline constexpr double kMinInputScale = 1e-3;

/// An affine map p -> (p - centre) / scale and its inverse. Built by normalizer_of.
struct InputNormalizer {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< centroid of the input points
  double scale = 1.0;                                ///< radius of the input points, >= kMinInputScale

  /// (p - centre) / scale for every row, computed in double and rounded to float.
  /// @param points K by 3, the input's units (any K >= 0: the input itself, or its target)
  /// @return K by 3, normalised
  [[nodiscard]] Cloud apply(const Cloud& points) const;

  /// q * scale + centre for every row, computed in double and rounded to float: back to the input's units.
  /// @param normalised K by 3 (a network output, a normalised target)
  /// @return K by 3
  [[nodiscard]] Cloud invert(const Cloud& normalised) const;
};

/// The normaliser of a network input: centre c = (1/n) sum_i p_i (accumulated in double),
/// scale = max(kMinInputScale, max_i |p_i - c|).
/// @param input n by 3, n >= 1, finite (the n network-input points of one patch, in metres)
/// @return the normaliser; apply(input) lies in the unit ball and has centroid 0 (up to float rounding)
/// @throws std::invalid_argument "pcdist::upsampler::normalizer_of: cloud input is empty" / "... has a
///   non-finite coordinate ..." 
/// @note Depends on `input` alone (deterministic for the same rows in the same order). O(n).
InputNormalizer normalizer_of(const Cloud& input);

}  // namespace pcdist::upsampler
