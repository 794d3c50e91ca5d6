// pcdist — one command over the suite: `pcdist <subcommand> ...`, `pcdist --help`.
// Exit codes: 0 success; 2 bad input or options (one line on stderr naming the file or option: usage
// errors, std::invalid_argument from the libraries, std::runtime_error from readers and writers);
// 1 anything else, as "internal error: ..." (out of memory, a failed internal check, an unknown exception).

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/provenance.hpp"
#include "usage_error.hpp"

int main(int argc, char** argv) {
  pcdist::record_command_line(argc, argv);  // for the `provenance` of every JSON written
  CLI::App app{"pcdist: point-cloud distances (CD, HD, EMD, Sinkhorn, SWD, SGW), perturbations, lidar data"};
  app.require_subcommand(1);
  // one line on stderr (CLI11's own messages add a second "Run with --help" line)
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return fmt::format("pcdist: {}\n", e.what()); });
  pcdist::cli::add_distance_command(app);
  pcdist::cli::add_metrics_command(app);
  pcdist::cli::add_info_command(app);
  pcdist::cli::add_decimate_command(app);
  pcdist::cli::add_patches_command(app);
  pcdist::cli::add_simulate_command(app);
  pcdist::cli::add_render_command(app);
  pcdist::cli::add_scanstats_command(app);
  pcdist::cli::add_sensitivity_command(app);
#ifdef PCDIST_WITH_TORCH
  pcdist::cli::add_upsample_command(app);
#else
  // built without LibTorch: `upsample` holds only the non-learned baselines
  app.add_subcommand("upsample", "Non-learned ring upsampling (built without LibTorch: only `baseline`)")
      ->require_subcommand(1);
#endif
  pcdist::cli::add_upsample_baseline_command(app);
  pcdist::cli::add_evaluate_command(app);
  pcdist::cli::add_calibrate_command(app);
  pcdist::cli::add_merge_command(app);
  pcdist::cli::add_version_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help (code 0) or the parse error
    return code == 0 ? 0 : pcdist::cli::kExitBadInput;
  } catch (...) {
    const auto* sub = app.get_subcommands().empty() ? nullptr : app.get_subcommands().front();
    const std::string who = sub ? "pcdist " + sub->get_name() : "pcdist";
    try {
      throw;
    } catch (const pcdist::cli::UsageError& e) {
      fmt::print(stderr, "{}: {}\n", who, e.what());
      return pcdist::cli::kExitBadInput;
    } catch (const std::invalid_argument& e) {  // the libraries' checks of inputs and options
      fmt::print(stderr, "{}: {}\n", who, e.what());
      return pcdist::cli::kExitBadInput;
    } catch (const std::runtime_error& e) {  // unreadable or malformed files, unwritable outputs
      fmt::print(stderr, "{}: {}\n", who, e.what());
      return pcdist::cli::kExitBadInput;
    } catch (const std::bad_alloc&) {
      fmt::print(stderr, "{}: internal error: out of memory (an option that scales memory, such as --points, "
                 "--levels or --emd-points, may ask for more than this machine has)\n", who);
      return pcdist::cli::kExitInternalError;
    } catch (const std::exception& e) {
      fmt::print(stderr, "{}: internal error: {}\n", who, e.what());
      return pcdist::cli::kExitInternalError;
    } catch (...) {
      fmt::print(stderr, "{}: internal error: unknown exception\n", who);
      return pcdist::cli::kExitInternalError;
    }
  }
  return 0;
}
