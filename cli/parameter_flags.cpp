#include "parameter_flags.hpp"

#include <cctype>

#include <fmt/format.h>

namespace pcdist::cli {

UsageError with_flag(const std::invalid_argument& error, const ParameterFlags& flags) {
  const std::string what = error.what();
  const auto colon = what.find(": ");
  if (colon == std::string::npos) return UsageError(what);
  const std::string function = what.substr(0, colon);
  const std::size_t start = colon + 2;
  std::size_t end = start;
  while (end < what.size() && (std::islower(static_cast<unsigned char>(what[end])) || what[end] == '_')) ++end;
  const auto it = flags.find(what.substr(start, end - start));
  if (it == flags.end()) return UsageError(what);
  return UsageError(fmt::format("--{}{} ({})", it->second, what.substr(end), function));
}

}  // namespace pcdist::cli
