#include "output_text.hpp"

#include <fstream>

#include <fmt/format.h>

#include "usage_error.hpp"

namespace pcdist::cli {

void write_output(const std::string& out, const std::string& text) {
  if (out.empty()) {
    fmt::print("{}", text);
    return;
  }
  std::ofstream f(out);
  if (!f) throw UsageError(fmt::format("--out {}: cannot open for writing", out));
  f << text;
  if (!f) throw UsageError(fmt::format("--out {}: write failed", out));
}

}  // namespace pcdist::cli
