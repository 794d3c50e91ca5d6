#pragma once
// A problem with what the user asked for (bad option, unreadable input): one line on stderr, exit 2.

#include <stdexcept>

namespace pcdist::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Exit code for bad input or options, as every pcdist subcommand documents.
inline constexpr int kExitBadInput = 2;
/// Exit code for anything else: a bug or the machine (out of memory), reported as "internal error: ...".
inline constexpr int kExitInternalError = 1;

}  // namespace pcdist::cli
