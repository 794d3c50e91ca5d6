#pragma once
// Each subcommand adds itself to the app; its callback runs after parsing and throws
// UsageError (or the libraries' std::invalid_argument / std::runtime_error) on bad input.

#include <array>
#include <string_view>

#include <CLI/CLI.hpp>

namespace pcdist::cli {

void add_distance_command(CLI::App& app);
void add_metrics_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_decimate_command(CLI::App& app);
/// `convert IN OUT [--to-range-image P]`: another point format, or points <-> a range image.
void add_convert_command(CLI::App& app);
void add_patches_command(CLI::App& app);
void add_partition_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_scanstats_command(CLI::App& app);
void add_sensitivity_command(CLI::App& app);
/// `upsample train|run|export|eval|bench` (LibTorch): only in pcdist-upsample (upsample_main.cpp).
void add_upsample_command(CLI::App& app);
/// The `upsample` subcommand's description and the subcommands add_upsample_command adds: `pcdist`
/// (main.cpp) lists the one and recognises the others without linking them.
inline constexpr const char* kUpsampleDescription = "Reference lidar upsampler (LibTorch): train, run, eval, bench";
inline constexpr std::array<std::string_view, 5> kLearnedUpsampleSubcommands = {"train", "run", "export", "eval",
                                                                                 "bench"};
/// Adds `baseline` to the `upsample` subcommand: call after add_upsample_command (or, in `pcdist`, after
/// adding a bare `upsample`).
void add_upsample_baseline_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
/// `merge SHARDS...`: the shards of `evaluate --shard I/N` combined into the unsharded result.
void add_merge_command(CLI::App& app);
/// `version [--json]`: revision and build (the provenance object).
void add_version_command(CLI::App& app);

}  // namespace pcdist::cli
