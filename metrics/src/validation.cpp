#include "pcdist/metrics/validation.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::metrics {

void require_valid_cloud(const Cloud& cloud, std::string_view function, std::string_view name) {
  if (cloud.rows() == 0) {
    throw std::invalid_argument(fmt::format("{}: cloud {} is empty", function, name));
  }
  for (Eigen::Index i = 0; i < cloud.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(cloud(i, k))) {
        throw std::invalid_argument(fmt::format("{}: cloud {} has a non-finite coordinate ({}) in point {}",
                                                function, name, cloud(i, k), i));
      }
    }
  }
}

void require_valid_pair(const Cloud& x, const Cloud& y, std::string_view function) {
  require_valid_cloud(x, function, "X");
  require_valid_cloud(y, function, "Y");
}

void require_equal_size_pair(const Cloud& x, const Cloud& y, std::string_view function) {
  require_valid_pair(x, y, function);
  if (x.rows() != y.rows()) {
    throw std::invalid_argument(fmt::format(
        "{}: needs clouds of equal size (a bijection), got {} and {} points", function, x.rows(), y.rows()));
  }
}

void require_positive(double value, std::string_view function, std::string_view name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(fmt::format("{}: {} must be finite and > 0, got {}", function, name, value));
  }
}

void require_weight_counts(const std::vector<double>& x_weights, const std::vector<double>& y_weights, const Cloud& x,
                           const Cloud& y, std::string_view function) {
  auto check = [&](const std::vector<double>& w, const Cloud& c, std::string_view name) {
    if (!w.empty() && static_cast<Eigen::Index>(w.size()) != c.rows()) {
      throw std::invalid_argument(
          fmt::format("{}: {} has {} entries, one per point needed ({} points)", function, name, w.size(), c.rows()));
    }
  };
  check(x_weights, x, "x_weights");
  check(y_weights, y, "y_weights");
}

std::vector<double> normalized_weights(const std::vector<double>& weights, long rows, std::string_view function,
                                       std::string_view name) {
  if (static_cast<long>(weights.size()) != rows) {
    throw std::invalid_argument(
        fmt::format("{}: {} has {} entries, one per point needed ({} points)", function, name, weights.size(), rows));
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!(std::isfinite(weights[i]) && weights[i] >= 0.0)) {
      throw std::invalid_argument(
          fmt::format("{}: {} must be finite and >= 0, got {} at index {}", function, name, weights[i], i));
    }
    sum += weights[i];
  }
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    throw std::invalid_argument(fmt::format("{}: {} must have a positive finite sum, got {}", function, name, sum));
  }
  std::vector<double> out(weights.size());
  for (std::size_t i = 0; i < weights.size(); ++i) out[i] = weights[i] / sum;
  return out;
}

}  // namespace pcdist::metrics
