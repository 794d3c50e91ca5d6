#pragma once
/// @file status.hpp
/// How an iterative metric ended. Non-convergence is reported here, never thrown.

#include <string_view>

namespace pcdist::metrics {

enum class Status {
  converged,       ///< stopping criterion met (closed-form metrics always report this)
  max_iterations,  ///< iteration or bid budget exhausted before the criterion was met
};

/// "converged" / "max_iterations" — the spelling used in CLI and JSON output.
constexpr std::string_view to_string(Status status) {
  switch (status) {
    case Status::converged: return "converged";
    case Status::max_iterations: return "max_iterations";
  }
  return "unknown";
}

}  // namespace pcdist::metrics
