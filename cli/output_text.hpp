#pragma once
// A command's text result: to the file of its --out, or to stdout without one.

#include <string>

namespace pcdist::cli {

/// Writes `text` to the file `out`, or to stdout when `out` is empty.
/// @throws UsageError "--out PATH: cannot open for writing" / "--out PATH: write failed"
void write_output(const std::string& out, const std::string& text);

}  // namespace pcdist::cli
