#include "pcdist/lidar/range_image.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/metrics/validation.hpp"

namespace pcdist::lidar {

Eigen::Index RangeImage::hits() const {
  Eigen::Index n = 0;
  for (const auto i : index) n += i >= 0;
  return n;
}

RangeImage rasterize(const Cloud& points, const std::vector<int>& rows, const RangeImageOptions& o) {
  constexpr const char* fn = "pcdist::lidar::rasterize";
  metrics::require_valid_cloud(points, fn, "points");
  if (static_cast<Eigen::Index>(rows.size()) != points.rows()) {
    throw std::invalid_argument(fmt::format("{}: {} row ids for {} points", fn, rows.size(), points.rows()));
  }
  if (o.height <= 0 || o.width <= 0) throw std::invalid_argument(fmt::format("{}: image size {} x {} must be positive", fn, o.height, o.width));
  if (!(std::isfinite(o.azimuth_min_rad) && std::isfinite(o.azimuth_max_rad) && o.azimuth_max_rad > o.azimuth_min_rad)) {
    throw std::invalid_argument(fmt::format("{}: empty azimuth sector [{}, {})", fn, o.azimuth_min_rad, o.azimuth_max_rad));
  }
  RangeImage img;
  img.height = o.height;
  img.width = o.width;
  img.azimuth_min_rad = o.azimuth_min_rad;
  img.azimuth_max_rad = o.azimuth_max_rad;
  const std::size_t cells = static_cast<std::size_t>(o.height) * o.width;
  img.range.assign(cells, 0.0f);
  img.index.assign(cells, -1);
  const double w = (o.azimuth_max_rad - o.azimuth_min_rad) / o.width;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const int row = rows[static_cast<std::size_t>(i)];
    if (row < 0 || row >= o.height) throw std::invalid_argument(fmt::format("{}: point {} has row {}, outside [0, {})", fn, i, row, o.height));
    const double x = points(i, 0), y = points(i, 1), z = points(i, 2);
    const double az = std::atan2(y, x);
    if (az < o.azimuth_min_rad || az >= o.azimuth_max_rad) { ++img.outside; continue; }
    int col = static_cast<int>(std::floor((o.azimuth_max_rad - az) / w));
    col = std::min(std::max(col, 0), o.width - 1);
    const std::size_t cell = static_cast<std::size_t>(row) * o.width + col;
    const float range = static_cast<float>(std::sqrt(x * x + y * y + z * z));
    if (img.index[cell] >= 0) {
      ++img.collisions;
      if (!(range < img.range[cell])) continue;
    }
    img.index[cell] = static_cast<std::int32_t>(i);
    img.range[cell] = range;
  }
  return img;
}

std::vector<Eigen::Index> kept_indices(const RangeImage& image) {
  std::vector<Eigen::Index> out;
  for (const auto i : image.index)
    if (i >= 0) out.push_back(i);
  return out;
}

Cloud to_cloud(const RangeImage& image, const Cloud& points) {
  const auto idx = kept_indices(image);
  Cloud out(static_cast<Eigen::Index>(idx.size()), 3);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    if (idx[k] >= points.rows()) throw std::invalid_argument("pcdist::lidar::to_cloud: range image refers to a point outside the cloud");
    out.row(static_cast<Eigen::Index>(k)) = points.row(idx[k]);
  }
  return out;
}

}  // namespace pcdist::lidar
