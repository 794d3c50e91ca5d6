// `pcdist version [--json]`: the build's revision, compiler, build type and -march (pcdist::build_info);
// --json prints the `provenance` object every JSON of the suite carries (the scripts that write results
// JSON take theirs from it, scripts/table_support.py).

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/build_info.hpp"
#include "pcdist/provenance.hpp"

namespace pcdist::cli {

void add_version_command(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("version", "Print the revision and build of this pcdist (--json: its provenance object)");
  cmd->add_flag("--json", *json, "The provenance object as JSON: revision, compiler, build type, march, flags, threads, command");
  cmd->callback([json] {
    if (*json) {
      fmt::print("{}\n", provenance().dump(2));
    } else {
      fmt::print("pcdist {} {} ({}, {}, -march={})\n", build_info::version(), build_info::revision(), build_info::compiler(),
                 build_info::build_type(), *build_info::march() ? build_info::march() : "(compiler default)");
    }
  });
}

}  // namespace pcdist::cli
