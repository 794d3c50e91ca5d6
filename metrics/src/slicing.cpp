#include "slicing.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/metrics/argsort.hpp"
#include "pcdist/metrics/directions.hpp"

namespace pcdist::metrics::detail {

Directions resolve_directions(const Directions& given, int projections, std::uint64_t seed,
                              std::string_view function) {
  if (given.rows() == 0) {
    if (projections <= 0) {
      throw std::invalid_argument(fmt::format("{}: the number of projections must be > 0, got {}", function, projections));
    }
    return random_directions(projections, seed);
  }
  for (Eigen::Index l = 0; l < given.rows(); ++l) {
    const double norm = given.row(l).norm();
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6) {
      throw std::invalid_argument(
          fmt::format("{}: direction {} must be a finite unit vector, has norm {}", function, l, norm));
    }
  }
  return given;
}

void SortedProjection::compute(const Cloud& cloud, const double* theta) {
  const auto n = static_cast<std::size_t>(cloud.rows());
  value.resize(n);
  key.resize(n);
  const float* p = cloud.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double v = static_cast<double>(p[3 * i]) * theta[0] + static_cast<double>(p[3 * i + 1]) * theta[1] +
                     static_cast<double>(p[3 * i + 2]) * theta[2];
    value[i] = v;
    key[i] = static_cast<float>(v);
  }
  radix_argsort(key, order, scratch);
}

OptionSpec projections_option() {
  return {.name = "projections", .cli_flag = "projections", .type = OptionType::integer,
          .default_value = std::int64_t{100}, .help = "L random directions", .minimum = 1.0, .maximum = 2147483647.0};
}

OptionSpec seed_option() {
  return {.name = "seed", .cli_flag = "seed", .type = OptionType::integer, .default_value = std::int64_t{0},
          .help = "seed of the directions (random_directions; any 64-bit integer, read as its unsigned bits)"};
}

}  // namespace pcdist::metrics::detail
