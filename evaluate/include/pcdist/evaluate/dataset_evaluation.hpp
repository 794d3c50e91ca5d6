#pragma once
/// @file dataset_evaluation.hpp
/// A data set of upsampled scans scored against their ground truth: the files paired by name, each scan
/// scored (evaluate_scan; whole scans or the patch protocol), the mean and 95 % bootstrap interval over
/// scans (dataset_report.hpp), resumable through a ResultJournal and divisible into shards (shards.hpp).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/evaluate/result_journal.hpp"
#include "pcdist/evaluate/scan_evaluation.hpp"
#include "pcdist/evaluate/shards.hpp"
#include "pcdist/lidar/point_file.hpp"

namespace pcdist::evaluate {

/// One scan of a data set: its files, and its name (the file-name stem; scans are ordered by it).
struct ScanFiles {
  std::string name, prediction, truth;
  std::string low;  ///< the low-resolution input; empty: rings are split by ring-id parity
};

/// How each scan is scored.
struct DatasetOptions {
  EvaluationOptions scoring;     ///< taus, voxel, EMD points, SWD projections, seed
  std::string rings = "auto";    ///< the ground truth's ring ids from: lidar::parse_ring_source's names
  std::string keep = "even";     ///< without a low-resolution input: the kept ring-id parity, even or odd
  int factor = 2;                ///< without a low-resolution input: one ring in `factor` kept (2, 4, 8; ring_split.hpp)
  lidar::ReadOptions read;       ///< how the prediction, ground-truth and low-resolution files are read
  int patches = 0;               ///< 0: whole scans; P: the patch protocol, P patches per scan (patch_regions)
  Eigen::Index patch_points = 8192;  ///< ground-truth points per patch
  std::optional<double> margin_m;    ///< border band masked out of each patch; default: the largest tau
  int bootstrap = 2000;              ///< resamples of the 95 % intervals (over a scan's patches, over scans)
};

/// @throws std::invalid_argument "pcdist::evaluate::validate_dataset_options: ..." naming the field: an
///   unknown rings or keep name, patches < 0, patch_points < 1, a margin that is not finite and >= 0,
///   bootstrap < 1, no tau (evaluate_scan checks the rest of `scoring`)
void validate_dataset_options(const DatasetOptions& options);

/// The patch protocol's border band: margin_m, else the largest tau.
double patch_margin(const DatasetOptions& options);

/// The files of a data set: the point files of `prediction_dir` paired with those of `truth_dir` (and
/// `low_dir`, when not empty) by file-name stem, by name.
struct DatasetFiles {
  std::vector<ScanFiles> scans;
  std::size_t unpaired_truths = 0;  ///< ground-truth files without a prediction (not scored)
};

/// @throws std::invalid_argument "pcdist::evaluate::pair_dataset_files: ..." for a folder that is not
///   one, two point files of one stem in a folder, no prediction, or a prediction without its ground
///   truth or low-resolution input.
DatasetFiles pair_dataset_files(const std::string& prediction_dir, const std::string& truth_dir, const std::string& low_dir = "");

/// One scan scored: to_json(evaluate_scan) of the whole scan, or the mean over its patches with
/// "patches" (each with "centre" and "radius_m") and "patches_ci95"; then "name", "files",
/// "points_in_files" and "ring_split". @throws what reading the files or evaluate_scan throws
nlohmann::json evaluate_scan_files(const ScanFiles& files, const DatasetOptions& options);

/// The "conventions" object of a run (conventions(), with the ring split's and the masking's description).
/// @param from_low true when the rings are split by the low-resolution inputs, false by parity
nlohmann::json dataset_conventions(const DatasetOptions& options, bool from_low);

/// Everything besides the files and the shard that decides a scan's scores: {"keep", "rings", "tau"
/// (comma-separated), "voxel", "patches", "patch_points", "margin" (null: the default), "emd_points",
/// "projections", "seed"}. Journals and shards of other settings are not mixed in.
nlohmann::json scoring_settings(const DatasetOptions& options);

/// A data-set run: what it scores and how, and the report's header (dataset_header).
struct DatasetRun {
  std::vector<ScanFiles> scans;  ///< the whole data set, by name
  DatasetOptions options;
  nlohmann::json header;         ///< dataset_header of the run (method, folders, bootstrap, seed, conventions)
  std::optional<Shard> shard;    ///< score only this shard's scans
};

/// The scans of `run` that its shard owns (all without a shard). @throws what validate_shard throws
std::vector<ScanFiles> shard_scans(const DatasetRun& run);

/// The header of a run's journal: {"header", "settings", "shard" (null without), "scans" (each "name
/// prediction truth low")}.
nlohmann::json journal_header(const DatasetRun& run);

/// Called after each scan is scored (not for those taken from the journal).
/// @param done scans done so far, journalled ones included; @param total the scans to do
using ScanScoredCallback = std::function<void(std::size_t done, std::size_t total, const ScanFiles& files, const nlohmann::json& scan)>;

/// Scores the scans of `run` that its shard owns, in order. With a journal (opened with
/// journal_header(run)), scans it holds are taken from it and each scan scored is appended to it.
/// @return one JSON per scan (evaluate_scan_files), in order
std::vector<nlohmann::json> evaluate_dataset_scans(const DatasetRun& run, ResultJournal* journal = nullptr,
                                                   const ScanScoredCallback& on_scan = {});

/// The shard JSON of a sharded run from its scans (shards.hpp). No provenance.
/// @throws std::invalid_argument when the run has no shard
nlohmann::json shard_result(const DatasetRun& run, const std::vector<nlohmann::json>& scans);

}  // namespace pcdist::evaluate
