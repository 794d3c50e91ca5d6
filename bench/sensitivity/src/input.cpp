#include "pcdist/sensitivity/input.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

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
  out.points = std::move(file.points);
  const auto it = std::find(file.extra_names.begin(), file.extra_names.end(), "ring");
  if (it != file.extra_names.end()) {
    const auto column = it - file.extra_names.begin();
    out.rings.resize(static_cast<std::size_t>(out.points.rows()));
    for (Eigen::Index i = 0; i < out.points.rows(); ++i) out.rings[i] = static_cast<int>(std::lround(file.extras(i, column)));
    out.rings_source = "file column 'ring'";
  } else {
    out.rings = estimate_rings(out.points);
    out.rings_source = "elevation gaps (estimated)";
  }
  return out;
}

std::vector<int> estimate_rings(const Cloud& cloud, double gap_degrees) {
  const auto n = static_cast<std::size_t>(cloud.rows());
  std::vector<double> elevation(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = cloud(i, 0), y = cloud(i, 1), z = cloud(i, 2);
    elevation[i] = std::atan2(z, std::hypot(x, y)) * 180.0 / std::numbers::pi;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return elevation[a] > elevation[b]; });
  std::vector<int> rings(n, 0);
  int ring = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && elevation[order[k - 1]] - elevation[order[k]] > gap_degrees) ++ring;
    rings[order[k]] = ring;
  }
  return rings;
}

Patch cut_patch(const SweepInput& input, Eigen::Index count, std::uint64_t seed) {
  const Eigen::Index n = input.points.rows();
  if (count < 1 || count > n) {
    throw std::invalid_argument(
        fmt::format("--points {}: the input {} has {} points; choose between 1 and {}", count, input.name, n, n));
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
  std::nth_element(rows.begin(), rows.begin() + (count - 1), rows.end(), closer);
  patch.radius = std::sqrt(d2[rows[count - 1]]);
  rows.resize(static_cast<std::size_t>(count));
  std::sort(rows.begin(), rows.end());
  patch.points.resize(count, 3);
  for (Eigen::Index k = 0; k < count; ++k) patch.points.row(k) = input.points.row(rows[k]);
  if (!input.rings.empty())
    for (const Eigen::Index r : rows) patch.rings.push_back(input.rings[r]);
  patch.source_rows = std::move(rows);
  return patch;
}

}  // namespace pcdist::sensitivity
