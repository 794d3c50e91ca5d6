#pragma once
/// @file dataset.hpp
/// Training and evaluation data for the 2x ring-upsampling task, from pcdist::lidar. Torch-free.
///
/// Scans come from the built-in simulator (default; `sim` or `sim:N` for N scans, seeds 1..N) or from a
/// folder of KITTI `.bin` files (`kitti:DIR`, firing order, rings from the order). The split is fixed and by
/// scan: the last `val_scans` scans (sorted by file name / seed) are held out. For `kitti:../shared/data/kitti`
/// (frames 000000-000007) that is training on 000000-000005 and validation on 000006-000007.
/// A pair is an extract_patch pair (lidar/patches.hpp): input = n points of the kept (even) rings, target =
/// the 2n-point full-resolution patch; both normalised by the full patch's centre and scale.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::upsampler {

struct DataSpec {
  bool kitti = false;
  std::string dir;         ///< kitti: the folder
  int sim_scans = 8;       ///< sim: number of simulated scans (street seeds 1 .. sim_scans)
  int val_scans = 2;       ///< held-out scans (the last ones)
  [[nodiscard]] std::string describe() const;
};

/// "sim", "sim:N" or "kitti:DIR". @throws std::invalid_argument naming the value otherwise.
DataSpec parse_data_spec(std::string_view text);

/// A full-resolution scan with a ring id per point.
struct ScanData {
  std::string name;        ///< file name or "sim-<seed>"
  Cloud points;            ///< N by 3, metres, sensor frame
  std::vector<int> ring;   ///< N
};

struct ScanSplit {
  std::vector<ScanData> train, val;
};

/// Loads (or simulates) the scans of `spec` and splits them.
/// @throws std::runtime_error naming the folder when it has fewer than val_scans + 1 `.bin` files, or a file
///   that cannot be read; std::invalid_argument for val_scans < 1.
ScanSplit load_scans(const DataSpec& spec);

/// One normalised training / evaluation pair.
struct PatchPair {
  Cloud input;    ///< n by 3, normalised: (p - centre) / scale
  Cloud target;   ///< 2n by 3, normalised
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double scale = 1.0;
  int scan = 0;   ///< index into the scan list it came from
};

/// `per_scan` pairs of n input points from every scan (lidar::extract_patches, seed `seed` xor scan index).
/// Scans too small for a patch are skipped; @throws std::runtime_error when no scan gives a patch.
std::vector<PatchPair> make_pairs(const std::vector<ScanData>& scans, std::int64_t n, int per_scan, std::uint64_t seed);

}  // namespace pcdist::upsampler
