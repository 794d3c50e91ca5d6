#include "output_text.hpp"

#include <fstream>

#include <fmt/format.h>

#include "usage_error.hpp"

namespace pcdist::cli {

void write_output(const std::string& out, const std::string& text, const std::string& flag) {
  if (out.empty()) {
    fmt::print("{}", text);
    return;
  }
  std::ofstream f(out);
  if (!f) throw UsageError(fmt::format("{} {}: cannot open for writing", flag, out));
  f << text;
  if (!f) throw UsageError(fmt::format("{} {}: write failed", flag, out));
}

}  // namespace pcdist::cli
