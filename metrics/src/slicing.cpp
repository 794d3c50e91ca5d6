#include "slicing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/metrics/argsort.hpp"

namespace pcdist::metrics::detail {

DirectionChunks::DirectionChunks(const Directions& given, int projections, std::uint64_t seed,
                                 std::string_view function, int chunk_size)
    : given_(given), stream_(seed), chunk_size_(chunk_size), total_(static_cast<int>(given.rows())) {
  if (given.rows() == 0) {
    if (projections <= 0) {
      throw std::invalid_argument(fmt::format("{}: projections must be > 0, got {}", function, projections));
    }
    total_ = projections;
  }
  for (Eigen::Index l = 0; l < given.rows(); ++l) {
    const double norm = given.row(l).norm();
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6) {
      throw std::invalid_argument(
          fmt::format("{}: directions: row {} must be a finite unit vector, has norm {}", function, l, norm));
    }
  }
}

bool DirectionChunks::next(Directions& chunk) {
  if (done_ == total_) return false;
  const int count = std::min(chunk_size_, total_ - done_);
  if (given_.rows() == 0) {
    stream_.next(chunk, count);
  } else {
    chunk = given_.middleRows(done_, count);
  }
  done_ += count;
  return true;
}

void SortedProjection::compute(const Cloud& cloud, const double* theta, std::vector<std::uint64_t>& sort_buffer) {
  const auto n = static_cast<std::size_t>(cloud.rows());
  value.resize(n);
  const float* p = cloud.data();
  for (std::size_t i = 0; i < n; ++i) {
    value[i] = static_cast<double>(p[3 * i]) * theta[0] + static_cast<double>(p[3 * i + 1]) * theta[1] +
                static_cast<double>(p[3 * i + 2]) * theta[2];
  }
  radix_argsort(value, order, sort_buffer);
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
