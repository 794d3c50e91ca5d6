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

}  // namespace pcdist::metrics
