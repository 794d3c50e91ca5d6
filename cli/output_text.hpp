#pragma once
// A command's text result: to the file of its --out, or to stdout without one.

#include <string>

namespace pcdist::cli {

/// Writes `text` to the file `out`, or to stdout when `out` is empty.
/// @param flag the option that named `out`, in messages
/// @throws UsageError "FLAG PATH: cannot open for writing" / "FLAG PATH: write failed"
void write_output(const std::string& out, const std::string& text, const std::string& flag = "--out");

}  // namespace pcdist::cli
