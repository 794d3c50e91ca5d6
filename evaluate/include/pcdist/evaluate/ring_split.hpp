#pragma once
/// @file ring_split.hpp
/// Which rings of a ground-truth scan the 2x task's low-resolution input kept, and which it dropped: the
/// dropped rings are the ones an upsampler must recover, so recall is reported on each part separately.

#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/decimation.hpp"

namespace pcdist::evaluate {

struct RingSplit {
  std::vector<char> ring_kept;      ///< per ring id of the ground truth (size = max id + 1)
  std::vector<char> point_dropped;  ///< per ground-truth point: its ring was dropped
  int kept_rings = 0, dropped_rings = 0;       ///< rings with points, on each side
  Eigen::Index kept_points = 0, dropped_points = 0;
  const char* method = "";          ///< "low" or "parity"
};

/// The split given the low-resolution input itself: a ground-truth ring is kept when at least half of its
/// points appear in `low` (same float32 coordinates, bit for bit: `pcdist decimate` copies them).
/// @param truth N by 3; @param truth_ring N ring ids >= 0; @param low M by 3
/// @throws std::invalid_argument for truth_ring.size() != N or a negative id; std::runtime_error when no
///   point of `low` is a ground-truth point (the files do not belong together).
/// @note O(N + M) with a hash set of coordinates.
RingSplit split_by_low(const Cloud& truth, const std::vector<int>& truth_ring, const Cloud& low);

/// The split by ring id, as `pcdist decimate --keep even|odd --factor F` makes it: ring r is kept when
/// r mod F = 0 (even) or 1 (odd) (lidar::is_kept); F = 2 is the parity split.
/// @throws std::invalid_argument for a negative id or a factor other than 2, 4, 8.
RingSplit split_by_parity(const std::vector<int>& truth_ring, lidar::KeepRings keep, int factor = 2);

}  // namespace pcdist::evaluate
