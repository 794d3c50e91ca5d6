#pragma once
/// @file naive.hpp
/// Plain double-precision O(n m) oracles for nearest-neighbour metrics, written for clarity only.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pcdist/cloud.hpp"

namespace pcdist::testing {

inline double naive_squared_distance(const Cloud& a, Eigen::Index i, const Cloud& b, Eigen::Index j) {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = double(a(i, k)) - double(b(j, k));
    s += d * d;
  }
  return s;
}

/// min_j d(a_i, b_j)^2 for every i.
inline std::vector<double> naive_min_squared(const Cloud& a, const Cloud& b) {
  std::vector<double> out(a.rows(), std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.rows(); ++j) out[i] = std::min(out[i], naive_squared_distance(a, i, b, j));
  return out;
}

}  // namespace pcdist::testing
