#pragma once
// `--shard I/N`: one of N deterministic parts of a job (data-set scans by file name, sweep jobs by index),
// for GNU parallel or a Slurm job array; `pcdist merge` puts the parts back together.

#include <string>

#include "pcdist/evaluate/shards.hpp"

namespace pcdist::cli {

/// The "kind" of the shard JSON that `pcdist sensitivity --shard I/N` writes (evaluate's: evaluate::kEvaluateShardKind).
inline constexpr const char* kSensitivityShardKind = "pcdist sensitivity shard";

/// "I/N" with 1 <= I <= N. @throws UsageError "--shard: ..." naming the text and the expected form.
evaluate::Shard parse_shard_flag(const std::string& text);

}  // namespace pcdist::cli
