#pragma once
/// @file patches.hpp
/// Deterministic training / evaluation pairs for 2x ring upsampling: a low-resolution patch of n
/// points from the kept rings and its full-resolution counterpart of 2n points from the same region.
///
/// Method. Patch k draws a centre point c (seeded, splitmix64 of (seed, k)) among the points of the
/// kept rings. The low patch is the n kept-ring points nearest to c (3D); the full patch is the low
/// patch plus the n dropped-ring points nearest to c. So the pair is aligned by construction: the
/// low patch is exactly the full patch's kept-ring part, the full patch holds n points of each ring
/// parity (as the 2x task does: every kept ring line plus the line between), both are balls around
/// the same centre with radii recorded (about equal, since both ring sets have about the same density),
/// and the low patch never contains a point of a dropped ring.
/// Normalisation: centre = mean of the full patch, scale = max distance of a full-patch point from it;
/// normalized() maps a cloud to (p - centre) / scale, so metrics can be reported normalised and,
/// multiplying distances by scale, in metres.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/lidar/decimation.hpp"

namespace pcdist::lidar {

struct PatchOptions {
  Eigen::Index points = 2048;          ///< n: low patch size; the full patch has 2n (paper: 2048; eval 4096 -> 8192)
  KeepRings keep = KeepRings::even;    ///< which rings form the low-resolution scan
  std::uint64_t seed = 0;
};

struct Patch {
  Cloud low;                           ///< n by 3, metres, rows of the scan (bit-identical)
  Cloud full;                          ///< 2n by 3, metres; the first n rows are `low`
  std::vector<Eigen::Index> low_index; ///< scan indices of low's rows
  std::vector<Eigen::Index> full_index;///< scan indices of full's rows
  Eigen::Index centre_index = -1;      ///< the drawn centre point (a kept-ring point)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< mean of the full patch
  double scale = 1.0;                  ///< max distance of a full-patch point from `centre`
  double low_radius = 0.0;             ///< distance of the farthest low-patch point from the centre point
  double dropped_radius = 0.0;         ///< same for the full patch's dropped-ring points
};

/// Patch number `k` (0-based) of the scan: deterministic in (scan, ring, options, k).
/// @param scan N by 3
/// @param ring N ring ids >= 0 (e.g. RingAssignment::ring)
/// @throws std::invalid_argument for an empty or non-finite scan, ring.size() != N, points < 1;
///   std::runtime_error "... needs n points on kept rings and n on dropped rings, has A and B"
///   when the scan is too small.
/// @note O(N log n). Thread safe.
Patch extract_patch(const Cloud& scan, const std::vector<int>& ring, const PatchOptions& options, int k);

/// Patches 0 .. count-1.
std::vector<Patch> extract_patches(const Cloud& scan, const std::vector<int>& ring, const PatchOptions& options, int count);

/// (p - patch.centre) / patch.scale for every row.
Cloud normalized(const Cloud& cloud, const Patch& patch);

}  // namespace pcdist::lidar
