#pragma once
/// @file status.hpp
/// How an iterative metric ended. Non-convergence is reported here, never thrown.

#include <string_view>

namespace pcdist::metrics {

enum class Status {
  converged,        ///< stopping criterion met (closed-form metrics always report this)
  max_iterations,   ///< iteration (or phase) budget exhausted before the criterion was met
  max_bids,         ///< the auction's bid budget exhausted before its gap target was met
  precision_limit,  ///< the criterion cannot be met at double precision (the result is the best reachable)
};

/// "converged" / "max_iterations" / "max_bids" / "precision_limit" — the spelling in CLI and JSON output.
constexpr std::string_view to_string(Status status) {
  switch (status) {
    case Status::converged: return "converged";
    case Status::max_iterations: return "max_iterations";
    case Status::max_bids: return "max_bids";
    case Status::precision_limit: return "precision_limit";
  }
  return "unknown";
}

}  // namespace pcdist::metrics
