#pragma once
/// @file splits.hpp
/// Named train / validation / test splits of the upsampling studies (data/splits.json): KITTI scans by
/// file name, simulated streets by sensor and seed. One file decides which scan is in which split, so
/// nothing depends on how many files a folder holds or on their order: a file added to the KITTI folder is
/// in no split until it is listed.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pcdist::evaluate {

/// The three split names, in this order: "train", "validation", "test".
const std::vector<std::string>& split_names();

struct DataSplits {
  /// split -> KITTI scan names (file stems, "000006"), as listed
  std::map<std::string, std::vector<std::string>> kitti;
  /// sensor ("hdl64", "waymo64", "hdl32") -> split -> street seeds, ascending
  std::map<std::string, std::map<std::string, std::vector<std::uint64_t>>> simulated;
  /// "fnv1a64:<16 hex digits>" of the file's bytes: which splits a model was trained on, for its provenance
  std::string content_hash;
};

/// Reads a splits file: {"kitti": {split: [names]}, "simulated": {sensor: {split: {"first_seed": s,
/// "count": n}}}} (other keys, such as "about", are ignored; a split may be absent).
/// @throws std::runtime_error "<path>: <reason>" for an unreadable file or malformed JSON;
///   std::invalid_argument "<path>: ..." for an unknown split name, a count < 1, or a scan or seed that is in
///   two splits (naming it).
DataSplits read_splits(const std::filesystem::path& path);

/// The splits file of this source tree (data/splits.json).
std::filesystem::path default_splits_path();

/// The split of KITTI scan `name` ("train", "validation", "test"), or "" when it is in none.
std::string split_of_kitti_scan(const DataSplits& splits, std::string_view name);

/// The `.bin` files of `split` in `dir`, in the order the splits file lists them.
/// @throws std::runtime_error "<dir>: split '<split>' lists <name>, which is not there" for a listed scan
///   without its file; std::invalid_argument for an unknown split name.
std::vector<std::filesystem::path> kitti_split_files(const DataSplits& splits, const std::filesystem::path& dir,
                                                     std::string_view split);

/// The street seeds of `sensor`'s `split` (empty when the file lists none).
/// @throws std::invalid_argument for an unknown split name.
std::vector<std::uint64_t> simulated_split_seeds(const DataSplits& splits, std::string_view sensor,
                                                 std::string_view split);

}  // namespace pcdist::evaluate
