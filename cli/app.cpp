#include "app.hpp"

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "pcdist/build_info.hpp"
#include "pcdist/provenance.hpp"
#include "metric_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

std::unique_ptr<CLI::App> make_root_app() {
  auto app = std::make_unique<CLI::App>(
      "pcdist: point-cloud distances (CD, HD, EMD, Sinkhorn, SWD, SGW), perturbations, lidar data", "pcdist");
  app->require_subcommand(1);
  app->set_version_flag("--version", fmt::format("pcdist {} ({})", build_info::version(), build_info::revision()),
                        "Print the version and revision, then exit");
  // one line on stderr (CLI11's own messages add a second "Run with --help" line)
  app->failure_message([](const CLI::App*, const CLI::Error& e) { return fmt::format("pcdist: {}\n", e.what()); });
  return app;
}

int run_app(CLI::App& app, int argc, char** argv) {
  record_command_line(argc, argv);  // for the `provenance` of every JSON written
  if (argc <= 1) {  // `pcdist` alone: what it can do, not an error
    fmt::print("{}", app.help());
    return 0;
  }
  // boolean metric flags work as switches (`--debiased`) as well as with a value (`--debiased true`)
  std::vector<std::string> words = with_switch_values(argc, argv);
  std::vector<char*> args;
  for (auto& w : words) args.push_back(w.data());
  try {
    app.parse(static_cast<int>(args.size()), args.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help (code 0) or the parse error
    return code == 0 ? 0 : kExitBadInput;
  } catch (...) {
    const auto* sub = app.get_subcommands().empty() ? nullptr : app.get_subcommands().front();
    const std::string who = sub ? "pcdist " + sub->get_name() : "pcdist";
    try {
      throw;
    } catch (const UsageError& e) {
      fmt::print(stderr, "{}: {}\n", who, e.what());
      return kExitBadInput;
    } catch (const std::invalid_argument& e) {  // the libraries' checks of inputs and options
      fmt::print(stderr, "{}: {}\n", who, e.what());
      return kExitBadInput;
    } catch (const std::runtime_error& e) {  // unreadable or malformed files, unwritable outputs
      fmt::print(stderr, "{}: {}\n", who, e.what());
      return kExitBadInput;
    } catch (const std::bad_alloc&) {
      fmt::print(stderr, "{}: internal error: out of memory (an option that scales memory, such as --points, "
                 "--levels or --emd-points, may ask for more than this machine has)\n", who);
      return kExitInternalError;
    } catch (const std::exception& e) {
      fmt::print(stderr, "{}: internal error: {}\n", who, e.what());
      return kExitInternalError;
    } catch (...) {
      fmt::print(stderr, "{}: internal error: unknown exception\n", who);
      return kExitInternalError;
    }
  }
  return 0;
}

}  // namespace pcdist::cli
