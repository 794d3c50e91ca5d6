#pragma once
/// @file dataset.hpp
/// Training and evaluation data for the 2x ring-upsampling task, from pcdist::lidar. Torch-free.
///
/// Scans come from the built-in simulator (`sim`, HDL-64E streets), from a folder of KITTI `.bin` files
/// (`kitti:DIR`, firing order, rings from the order), or both (`kitti:DIR+sim`). Which scan trains and which
/// validates is decided by name in a splits file (data/splits.json, evaluate/splits.hpp): the KITTI scans the
/// train and validation splits list (by file name; other files in the folder are in neither), and the hdl64
/// street seeds of the same two splits. `sim:N` takes the first N seeds of each of the two splits (growing N
/// never moves a street from one split to the other). Nothing depends on how many files a folder holds.
/// A pair is an extract_patch pair (lidar/patches.hpp): input = n points of the kept (even) rings, target =
/// the 2n-point full-resolution patch; both normalised by the INPUT's normaliser (input_normalizer.hpp:
/// centroid and radius of the n input points), the one `upsample run` uses. Nothing of the target (its
/// dropped-ring points, centre, size or extent) enters the input or its normaliser (lidar::Patch::centre
/// and scale, which are the full patch's, are not used).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::upsampler {

struct DataSpec {
  bool kitti = false;
  std::string dir;         ///< kitti: the folder
  int sim_scans = -1;      ///< simulated streets per split: -1 all it lists, 0 none (kitti only), N its first N
  std::string splits;      ///< the splits file; "" is evaluate::default_splits_path()
  std::string train_split = "train";       ///< the split trained on
  std::string val_split = "validation";    ///< the split validated (and by `eval --split val` scored) on
  /// "sim", "sim:N", "kitti:DIR", "kitti:DIR+sim" or "kitti:DIR+sim:N" (the split names and file are not in it)
  [[nodiscard]] std::string describe() const;
};

/// "sim", "sim:N", "kitti:DIR", "kitti:DIR+sim" or "kitti:DIR+sim:N" with the default splits.
/// @throws std::invalid_argument "data '<text>': expected ..." otherwise.
DataSpec parse_data_spec(std::string_view text);

/// A full-resolution scan with a ring id per point.
struct ScanData {
  std::string name;        ///< file name or "sim-<seed>"
  Cloud points;            ///< N by 3, metres, sensor frame
  std::vector<int> ring;   ///< N
  /// N by 3 or empty: for a kept-ring point (lidar::is_kept(ring, even)), its partner on the new ring below
  /// from the interp baseline run on the scan's kept rings (interp_partners); other rows unused.
  Cloud partner;
};

/// For every point of `low` (a low-resolution scan with ring ids), the point the interp baseline
/// (lidar::upsample_rings, default options, no beam table) makes from it on the new ring below; the point
/// itself where it makes none (the lowest ring, gaps). N by 3, metres.
/// @throws std::invalid_argument from lidar::upsample_rings.
Cloud interp_partners(const Cloud& low, const std::vector<int>& ring);

/// Fills scan.partner: interp_partners of the scan's kept (even) rings, scattered to their rows.
void add_interp_partners(ScanData& scan);

struct ScanSplit {
  std::vector<ScanData> train, val;
  std::string splits_hash;  ///< evaluate::DataSplits::content_hash of the splits file they were chosen by
};

/// Which of the two splits load_scans reads (the other stays empty; both names are still checked).
enum class SplitsToLoad { both, train, validation };

/// Loads (or simulates) the scans of `spec`'s train and validation splits (or only one of them).
/// @throws std::runtime_error "<dir>: split '<split>' lists <name>, which is not there" for a listed KITTI scan
///   without its file, "load_scans: ..." for a missing folder or a split with no scans, and what
///   evaluate::read_splits throws for the splits file; std::invalid_argument "load_scans: ..." for an unknown
///   split name or the same split for training and validation.
ScanSplit load_scans(const DataSpec& spec, SplitsToLoad which = SplitsToLoad::both);

/// One normalised training / evaluation pair. With N = normalizer_of(input_points) (input_normalizer.hpp):
/// input = N.apply(input_points), target = N.apply(full patch), centre = N.centre, scale = N.scale.
struct PatchPair {
  Cloud input_points;  ///< n by 3, metres: the input's scan rows as they are (what `upsample run` is given)
  Cloud input;         ///< n by 3, normalised: (p - centre) / scale; the network's input, bit for bit
  Cloud target;        ///< 2n by 3, normalised with the input's centre and scale (may leave the unit ball)
  Cloud partner;       ///< n by 3, normalised like input: each input point's interp partner (ScanData::partner);
                       ///< empty when the scan has none
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< centroid of input_points, metres
  double scale = 1.0;  ///< radius of input_points about centre, metres (>= kMinInputScale); metres = normalised * scale
  Eigen::Vector3f sensor = Eigen::Vector3f::Zero();  ///< the sensor origin in the normalised frame: -centre / scale
  int scan = 0;        ///< index into the scan list it came from
};

/// `per_scan` pairs of n input points from every scan (lidar::extract_patches, seed `seed` xor scan index),
/// each normalised by its input (see PatchPair).
/// @param scans full-resolution scans with ring ids; the even rings are kept as the input
/// @param n input points per patch (the target has 2n)
/// @return the pairs, scan by scan; deterministic in (scans, n, per_scan, seed)
/// @throws std::runtime_error when no scan gives a patch (scans too small for one are skipped; the message is
///   the last scan's reason), std::invalid_argument from lidar::extract_patches for bad scans or n < 1
/// @note The input points, and so input, centre and scale, depend only on the kept-ring points of a scan:
///   moving or changing its dropped-ring points changes the targets alone.
std::vector<PatchPair> make_pairs(const std::vector<ScanData>& scans, std::int64_t n, int per_scan, std::uint64_t seed);

/// Augmentation: rotates input, target, partner and sensor by `angle` radians about the z axis (through the
/// normalised frame's origin, the input centroid) and, when `mirror`, negates y afterwards. A rigid motion
/// (or reflection) in the horizontal plane: scan lines stay scan lines, the pair stays aligned; input_points,
/// centre and scale (metres, for scoring) are left as they are.
void augment_pair(PatchPair& pair, double angle, bool mirror);

}  // namespace pcdist::upsampler
