#pragma once
/// @file shards.hpp
/// A data-set evaluation in N deterministic parts (shards), for GNU parallel or a Slurm job array, and
/// the parts put back together into exactly the result of the whole run.
///
/// A shard JSON: {"kind": kEvaluateShardKind, "shard": {"index", "count"}, "data_set_scans": the data
/// set's scan count, "header": dataset_header, "settings": scoring_settings, "scans": the shard's scans}.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pcdist::evaluate {

/// Shard I of N of a sorted work list.
struct Shard {
  int index = 1;  ///< I, 1-based (GNU parallel's {#}, a Slurm array task id from 1)
  int count = 1;  ///< N >= 1

  /// Item `position` of the sorted work list belongs to this shard: position mod N == I - 1
  /// (round robin, so shards differ in size by at most one item).
  [[nodiscard]] bool owns(std::size_t position) const {
    return position % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1);
  }
  [[nodiscard]] nlohmann::json to_json() const { return {{"index", index}, {"count", count}}; }
};

/// @throws std::invalid_argument "pcdist::evaluate::validate_shard: ..." unless 1 <= index <= count.
void validate_shard(const Shard& shard);

/// The "kind" of a data-set evaluation's shard JSON.
inline constexpr const char* kEvaluateShardKind = "pcdist evaluate shard";

/// Checks the keys every shard JSON has: a string "kind" and "shard", an object with integers "index" and "count".
/// @param name the shard's name in messages (its file)
/// @throws std::invalid_argument "NAME: a shard needs \"KEY\" (...)" naming the first key missing or of the wrong type
void check_shard_keys(const nlohmann::json& shard, const std::string& name);

/// check_shard_keys and the keys merge_evaluation_shards reads: "header" (an object with an unsigned
/// "seed", "bootstrap", "method", "prediction_dir", "truth_dir", "low_dir", "conventions"), "settings",
/// "data_set_scans" (unsigned), "scans" (an array of objects with a string "name").
/// @throws std::invalid_argument "NAME: a shard needs \"KEY\" (...)" naming the first key missing or of the wrong type
void check_evaluation_shard_keys(const nlohmann::json& shard, const std::string& name);

/// Checks that `shards` (each passed by check_shard_keys) are of one "kind" and are the N parts of a
/// run, each once. @param names one per shard, for the messages
/// @throws std::invalid_argument naming the shard at fault ("given twice", "missing shard(s) 2, 3 of 4", ...)
void check_shard_partition(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names);

/// The evaluation of a data set from all its shards: dataset_report of the scans of every shard, by
/// name — exactly the unsharded run's report (the mean and the interval are recomputed over all scans).
/// No provenance. Checks the keys (check_evaluation_shard_keys), the kind and the partition first.
/// @param names one per shard, for the messages
/// @throws std::invalid_argument "pcdist::evaluate::merge_evaluation_shards: ..." for shards of different
///   runs (header, settings or data set differ), a scan in two shards, or fewer scans than the data set has
nlohmann::json merge_evaluation_shards(const std::vector<nlohmann::json>& shards, const std::vector<std::string>& names);

}  // namespace pcdist::evaluate
