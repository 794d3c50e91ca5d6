#pragma once
// The entry point every pcdist executable shares (`pcdist`, and `pcdist-upsample` behind `pcdist upsample`):
// the root app and the one rule that turns what a command throws into a message and an exit code.

#include <memory>

#include <CLI/CLI.hpp>

namespace pcdist::cli {

/// The root `pcdist` app: its description, one subcommand required, one-line parse errors on stderr.
std::unique_ptr<CLI::App> make_root_app();

/// Parses argv into `app` and runs the chosen subcommand. Exit codes: 0 success; 2 bad input or options
/// (one line on stderr naming the file or option: usage errors, std::invalid_argument from the libraries,
/// std::runtime_error from readers and writers); 1 anything else, as "internal error: ..." (out of memory,
/// a failed internal check, an unknown exception). Records the command line for every JSON's provenance.
int run_app(CLI::App& app, int argc, char** argv);

}  // namespace pcdist::cli
