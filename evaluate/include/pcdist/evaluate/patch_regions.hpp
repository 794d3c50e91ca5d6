#pragma once
/// @file patch_regions.hpp
/// The paper's patch protocol for scoring: balls around seeded centres, each holding a fixed number of
/// ground-truth points (8192 for the 2x task's evaluation), with a border band masked out.
///
/// Patch k: centre c = a ground-truth point of a KEPT ring (the input's points; std::mt19937_64(seed + k)),
/// R = the distance from c of the `points`-th nearest ground-truth point, and the scored points of either
/// cloud are those with ||p - c|| < R - margin. Points in the band [R - margin, R) still serve as nearest
/// neighbours (evaluate_scan searches all points), so nothing near the border is scored against a
/// neighbourhood the patch cut off.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/evaluate/ring_split.hpp"

namespace pcdist::evaluate {

struct PatchRegion {
  Eigen::Index centre_index = -1;  ///< ground-truth point at the centre
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_m = 0.0;           ///< R
  double scored_radius_m = 0.0;    ///< R - margin
  std::vector<char> prediction_scored, truth_scored;
};

/// Patches 0 .. count-1. `points` is clamped to the ground truth's size (then the patch is the whole scan).
/// @throws std::invalid_argument for count < 1, points < 1, margin < 0 or non-finite, a split that does not
///   match `truth`, no kept-ring point to centre on, or a patch whose scored ball is empty (margin >= R).
/// @note O(count (N + M)).
std::vector<PatchRegion> patch_regions(const Cloud& prediction, const Cloud& truth, const RingSplit& split, int count,
                                       Eigen::Index points, double margin_m, std::uint64_t seed);

}  // namespace pcdist::evaluate
