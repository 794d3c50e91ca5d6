#pragma once
/// @file provenance.hpp
/// The `provenance` object of every JSON the suite writes (the CLI, training logs): what made the numbers.
///   {"revision": "v0-123-gabc-dirty", "compiler": "GNU 12.2.0", "build_type": "Release",
///    "march": "native", "cxx_flags": "...", "threads": 2, "seed": 0 | null, "command": ["pcdist", ...]}
/// revision is pcdist::build_info::revision() ("-dirty": built with uncommitted changes); threads is
/// omp_get_max_threads() when the JSON is written; seed is the command's seed (null when it has none).

#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

namespace pcdist {

/// Remembers the command line (the CLI's main() calls it once, before parsing; empty otherwise).
void record_command_line(int argc, const char* const* argv);

/// The provenance object for a JSON written now.
nlohmann::json provenance(std::optional<std::uint64_t> seed = std::nullopt);

}  // namespace pcdist
