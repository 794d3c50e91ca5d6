#pragma once
// `--shard I/N`: one of N deterministic parts of a job (data-set scans by file name, sweep jobs by index),
// for GNU parallel or a Slurm job array; `pcdist merge` puts the parts back together.

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace pcdist::cli {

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

/// The "kind" of the shard JSON that `pcdist evaluate --shard I/N` and `pcdist sensitivity --shard I/N` write.
inline constexpr const char* kEvaluateShardKind = "pcdist evaluate shard";
inline constexpr const char* kSensitivityShardKind = "pcdist sensitivity shard";

/// "I/N" with 1 <= I <= N. @throws UsageError "--shard: ..." naming the text and the expected form.
Shard parse_shard(const std::string& text);

}  // namespace pcdist::cli
