#pragma once
// The metrics' options as CLI flags, generated from metric_specs(): one flag per distinct
// OptionSpec::cli_flag (metrics that share a flag, like --projections for swd and sgw, get the same
// value), help text and defaults from the specs. Used by `pcdist distance` and `pcdist sensitivity`.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "pcdist/metrics/metric_spec.hpp"

namespace pcdist::cli {

/// The command line with "true" inserted after every boolean metric flag written as a switch, so that
/// `--debiased` alone means `--debiased true`: a boolean flag takes the next word only when it is one of
/// true/false/1/0/on/off/yes/no (so a switch before the input files leaves them alone). argv[0] kept.
std::vector<std::string> with_switch_values(int argc, char** argv);

class MetricFlags {
 public:
  /// Adds --<cli_flag> for every option of every metric, except the flags in `skip` (which the command
  /// defines itself). Call before parsing; `this` must outlive the parse.
  void add_to(CLI::App* command, const std::set<std::string>& skip = {});
  /// The options of `spec` the user set on the command line, parsed to their types.
  /// @throws UsageError "--<flag>: <reason>" for a value that does not parse
  std::map<std::string, metrics::OptionValue> given_for(const metrics::MetricSpec& spec) const;
  /// given_for(spec) resolved against the spec (defaults, validation).
  /// @throws UsageError naming the flag for a value out of range
  metrics::MetricOptions options_for(const metrics::MetricSpec& spec) const;
  /// The text given for a flag, if any (for flags a command also uses itself, like --seed).
  std::optional<std::string> raw(const std::string& flag) const;
  /// "--flag value" for every flag given, in flag order (for the command line a JSON records).
  std::string given_text() const;

 private:
  std::map<std::string, std::optional<std::string>> values_;  // by cli_flag
};

}  // namespace pcdist::cli
