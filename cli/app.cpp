#include "app.hpp"

#include <cstdio>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "pcdist/provenance.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

std::unique_ptr<CLI::App> make_root_app() {
  auto app = std::make_unique<CLI::App>(
      "pcdist: point-cloud distances (CD, HD, EMD, Sinkhorn, SWD, SGW), perturbations, lidar data");
  app->require_subcommand(1);
  // one line on stderr (CLI11's own messages add a second "Run with --help" line)
  app->failure_message([](const CLI::App*, const CLI::Error& e) { return fmt::format("pcdist: {}\n", e.what()); });
  return app;
}

int run_app(CLI::App& app, int argc, char** argv) {
  record_command_line(argc, argv);  // for the `provenance` of every JSON written
  try {
    app.parse(argc, argv);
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
