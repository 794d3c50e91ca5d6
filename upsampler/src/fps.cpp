#include "pcdist/upsampler/fps.hpp"

#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::upsampler {

std::vector<std::int64_t> farthest_point_sampling(const float* xyz, std::int64_t n, std::int64_t count,
                                                  std::int64_t start) {
  if (count < 1 || count > n)
    throw std::invalid_argument(fmt::format("farthest_point_sampling: count {} outside [1, {}]", count, n));
  if (start < 0 || start >= n)
    throw std::invalid_argument(fmt::format("farthest_point_sampling: start {} outside [0, {})", start, n));
  std::vector<float> best(static_cast<std::size_t>(n), std::numeric_limits<float>::infinity());
  std::vector<std::int64_t> out;
  out.reserve(static_cast<std::size_t>(count));
  std::int64_t current = start;
  for (std::int64_t t = 0; t < count; ++t) {
    out.push_back(current);
    const float cx = xyz[3 * current], cy = xyz[3 * current + 1], cz = xyz[3 * current + 2];
    std::int64_t arg = 0;
    float far = -1.0f;
    for (std::int64_t i = 0; i < n; ++i) {
      const float dx = xyz[3 * i] - cx, dy = xyz[3 * i + 1] - cy, dz = xyz[3 * i + 2] - cz;
      const float d = dx * dx + dy * dy + dz * dz;
      float& b = best[static_cast<std::size_t>(i)];
      if (d < b) b = d;
      if (b > far) {
        far = b;
        arg = i;
      }
    }
    current = arg;
  }
  return out;
}

std::vector<std::int64_t> farthest_point_sampling(const Cloud& points, std::int64_t count, std::int64_t start) {
  return farthest_point_sampling(points.data(), points.rows(), count, start);
}

}  // namespace pcdist::upsampler
