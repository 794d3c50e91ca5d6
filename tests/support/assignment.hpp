#pragma once
/// @file assignment.hpp
/// Checks on assignments (auction and exact EMD): phi[i] is the point of Y matched to point i of X.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace pcdist::testing {

/// True when phi is a permutation of 0..n-1 (every point of Y matched exactly once).
inline bool is_permutation(const std::vector<std::int32_t>& phi, Eigen::Index n) {
  if (static_cast<Eigen::Index>(phi.size()) != n) return false;
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  for (const auto j : phi) {
    if (j < 0 || j >= n || seen[static_cast<std::size_t>(j)]) return false;
    seen[static_cast<std::size_t>(j)] = 1;
  }
  return true;
}

}  // namespace pcdist::testing
