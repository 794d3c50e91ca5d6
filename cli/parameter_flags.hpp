#pragma once
// Library messages name the function and the parameter ("pcdist::sensitivity::validate_sweep_options:
// levels must be >= 2, got 1"); a command maps its parameters to its flags here, so the user reads the
// flag ("--levels must be >= 2, got 1 (pcdist::sensitivity::validate_sweep_options)"). The metrics'
// options have their own table, OptionSpec::cli_flag (metric_flags.hpp).

#include <map>
#include <stdexcept>
#include <string>

#include "usage_error.hpp"

namespace pcdist::cli {

/// Parameter name -> flag without dashes, e.g. {"max_level", "max"}.
using ParameterFlags = std::map<std::string, std::string>;

/// For a message "<function>: <parameter><rest>" whose <parameter> is in `flags`:
/// UsageError("--<flag><rest> (<function>)"); any other message unchanged, as a UsageError.
UsageError with_flag(const std::invalid_argument& error, const ParameterFlags& flags);

}  // namespace pcdist::cli
