#include "pcdist/lidar/decimation.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace pcdist::lidar {

KeepRings parse_keep_rings(std::string_view name) {
  if (name == "even") return KeepRings::even;
  if (name == "odd") return KeepRings::odd;
  throw std::invalid_argument(fmt::format("keep rings: expected even or odd, got '{}'", name));
}

void check_decimation_factor(int factor, const char* function) {
  if (factor != 2 && factor != 4 && factor != 8)
    throw std::invalid_argument(fmt::format("{}: factor must be 2, 4 or 8, got {}", function, factor));
}

std::vector<Eigen::Index> decimate_indices(const std::vector<int>& ring, KeepRings keep, int factor) {
  check_decimation_factor(factor, "pcdist::lidar::decimate");
  std::vector<Eigen::Index> out;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (ring[i] < 0) throw std::invalid_argument(fmt::format("pcdist::lidar::decimate: point {} has ring {}", i, ring[i]));
    if (is_kept(ring[i], keep, factor)) out.push_back(static_cast<Eigen::Index>(i));
  }
  return out;
}

PointFile decimate(const PointFile& file, const std::vector<int>& ring, KeepRings keep, int factor) {
  const Eigen::Index n = file.points.rows();
  if (static_cast<Eigen::Index>(ring.size()) != n) {
    throw std::invalid_argument(fmt::format("pcdist::lidar::decimate: {} ring ids for {} points", ring.size(), n));
  }
  const auto kept = decimate_indices(ring, keep, factor);
  if (kept.empty()) {
    throw std::runtime_error(factor == 2 ? fmt::format("pcdist::lidar::decimate: no point on a {} ring", keep == KeepRings::even ? "even" : "odd")
                                         : fmt::format("pcdist::lidar::decimate: no point on a ring r with r mod {} = {}", factor,
                                                       keep == KeepRings::even ? 0 : 1));
  }
  PointFile out;
  std::vector<Eigen::Index> columns;
  for (std::size_t c = 0; c < file.extra_names.size(); ++c)
    if (file.extra_names[c] != "ring") { out.extra_names.push_back(file.extra_names[c]); columns.push_back(static_cast<Eigen::Index>(c)); }
  out.extra_names.push_back("ring");
  const auto m = static_cast<Eigen::Index>(kept.size());
  out.points.resize(m, 3);
  out.extras.resize(m, static_cast<Eigen::Index>(out.extra_names.size()));
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::Index i = kept[static_cast<std::size_t>(k)];
    out.points.row(k) = file.points.row(i);
    for (std::size_t c = 0; c < columns.size(); ++c) out.extras(k, static_cast<Eigen::Index>(c)) = file.extras(i, columns[c]);
    out.extras(k, out.extras.cols() - 1) = static_cast<float>(ring[static_cast<std::size_t>(i)]);
  }
  return out;
}

}  // namespace pcdist::lidar
