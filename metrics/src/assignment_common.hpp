#pragma once
/// @file assignment_common.hpp
/// Private helpers shared by auction_emd.cpp and emd_exact.cpp: exact (double) pair costs,
/// assignment values and gradients through an assignment.

#include <cmath>
#include <cstdint>
#include <vector>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/ground_cost.hpp"

namespace pcdist::metrics::assignment {

/// c(x_i, y_j) in double from the float coordinates: ||x_i - y_j|| or ||x_i - y_j||^2.
inline double pair_cost(const Cloud& x, Eigen::Index i, const Cloud& y, Eigen::Index j, GroundCost cost) {
  const double dx = static_cast<double>(x(i, 0)) - static_cast<double>(y(j, 0));
  const double dy = static_cast<double>(x(i, 1)) - static_cast<double>(y(j, 1));
  const double dz = static_cast<double>(x(i, 2)) - static_cast<double>(y(j, 2));
  const double d2 = dx * dx + dy * dy + dz * dz;
  return cost == GroundCost::euclidean ? std::sqrt(d2) : d2;
}

/// (1/n) sum_i c(x_i, y_phi(i)), accumulated in double. O(n).
inline double assignment_value(const Cloud& x, const Cloud& y, const std::vector<std::int32_t>& phi,
                               GroundCost cost) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) sum += pair_cost(x, i, y, phi[static_cast<std::size_t>(i)], cost);
  return sum / static_cast<double>(x.rows());
}

/// d/dX of (1/n) sum_i c(x_i, y_phi(i)) with phi held fixed, #X by 3:
/// euclidean (x_i - y_phi(i)) / (n ||x_i - y_phi(i)||) (0 where the distance is 0, a subgradient),
/// squared 2 (x_i - y_phi(i)) / n. O(n).
inline CloudGradient assignment_gradient(const Cloud& x, const Cloud& y, const std::vector<std::int32_t>& phi,
                                         GroundCost cost) {
  const Eigen::Index n = x.rows();
  CloudGradient grad(n, 3);
  const double inv_n = 1.0 / static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = phi[static_cast<std::size_t>(i)];
    double d[3];
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      d[k] = static_cast<double>(x(i, k)) - static_cast<double>(y(j, k));
      d2 += d[k] * d[k];
    }
    double scale = 2.0 * inv_n;
    if (cost == GroundCost::euclidean) scale = d2 > 0.0 ? inv_n / std::sqrt(d2) : 0.0;
    for (int k = 0; k < 3; ++k) grad(i, k) = static_cast<float>(scale * d[k]);
  }
  return grad;
}

/// d/dY of the same value from its d/dX `gradient_x`: row phi(i) is -row i (c depends on x_i - y_phi(i)).
inline CloudGradient gradient_of_targets(const CloudGradient& gradient_x, const std::vector<std::int32_t>& phi) {
  CloudGradient grad(gradient_x.rows(), 3);
  for (Eigen::Index i = 0; i < gradient_x.rows(); ++i) grad.row(phi[static_cast<std::size_t>(i)]) = -gradient_x.row(i);
  return grad;
}

}  // namespace pcdist::metrics::assignment
