#include "subsample.hpp"

#include <fmt/format.h>

#include "pcdist/metrics/subsample.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

Cloud subsample(const Cloud& cloud, Eigen::Index count, std::uint64_t seed, const char* what) {
  if (count < 1 || count > cloud.rows()) {
    throw UsageError(fmt::format("--equalize {}: {} has {} points; choose N between 1 and the smaller cloud's size",
                                 count, what, cloud.rows()));
  }
  return metrics::subsample(cloud, count, seed);
}

}  // namespace pcdist::cli
