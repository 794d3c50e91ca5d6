#include "pcdist/sensitivity/input.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/lidar/rings.hpp"
#include "pcdist/lidar/sensor.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "pcdist/perturb/random.hpp"

namespace pcdist::sensitivity {
SweepInput simulated_input(std::uint64_t seed) {
  lidar::Scan scan = lidar::simulate_street(lidar::hdl64_sensor(), seed);
  SweepInput out;
  out.name = "simulate:street/hdl64";
  out.points = std::move(scan.points);
  out.rings = std::move(scan.ring);
  out.rings_source = "simulator beam index";
  return out;
}

SweepInput file_input(const std::filesystem::path& path, const lidar::ReadOptions& options) {
  lidar::PointFile file = lidar::read_point_file(path, options);
  SweepInput out;
  out.name = path.string();
  // the suite's one ring definition: the file's ring column, else firing order (lidar/rings.hpp)
  const bool has_column = std::find(file.extra_names.begin(), file.extra_names.end(), "ring") != file.extra_names.end();
  out.rings = lidar::assign_rings(file, lidar::RingSource::automatic).ring;
  out.rings_source = has_column ? "file column 'ring'" : "firing order";
  out.points = std::move(file.points);
  return out;
}

Patch cut_patch(const SweepInput& input, Eigen::Index points, std::uint64_t seed) {
  const Eigen::Index n = input.points.rows();
  if (points < 1 || points > n) {
    throw std::invalid_argument(
        fmt::format("pcdist::sensitivity::cut_patch: points {}: the input {} has {} points; choose between 1 and {}",
                    points, input.name, n, n));
  }
  perturb::Rng rng(seed);
  Patch patch;
  patch.centre_row = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(n)));
  const Eigen::Vector3d centre = input.points.row(patch.centre_row).cast<double>().transpose();
  std::vector<double> d2(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) d2[i] = (input.points.row(i).cast<double>().transpose() - centre).squaredNorm();
  std::vector<Eigen::Index> rows(static_cast<std::size_t>(n));
  std::iota(rows.begin(), rows.end(), Eigen::Index{0});
  const auto closer = [&](Eigen::Index a, Eigen::Index b) { return d2[a] < d2[b] || (d2[a] == d2[b] && a < b); };
  std::nth_element(rows.begin(), rows.begin() + (points - 1), rows.end(), closer);
  patch.radius = std::sqrt(d2[rows[points - 1]]);
  rows.resize(static_cast<std::size_t>(points));
  std::sort(rows.begin(), rows.end());
  patch.points.resize(points, 3);
  for (Eigen::Index k = 0; k < points; ++k) patch.points.row(k) = input.points.row(rows[k]);
  if (!input.rings.empty())
    for (const Eigen::Index r : rows) patch.rings.push_back(input.rings[r]);
  patch.source_rows = std::move(rows);
  return patch;
}

}  // namespace pcdist::sensitivity
