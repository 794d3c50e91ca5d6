#include "pcdist/sensitivity/input.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/perturb/random.hpp"

namespace pcdist::sensitivity {
namespace {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

struct Box {
  Eigen::Vector3d lo, hi;
};
struct Pole {
  double x, y, radius, top;
};

/// Slab test: entry distance of the ray (origin 0, direction d) into the box, or kNoHit.
double hit_box(const Box& box, const Eigen::Vector3d& d) {
  double t_in = 0.0, t_out = kNoHit;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (0.0 < box.lo[k] || 0.0 > box.hi[k]) return kNoHit;
      continue;
    }
    double a = box.lo[k] / d[k], b = box.hi[k] / d[k];
    if (a > b) std::swap(a, b);
    t_in = std::max(t_in, a);
    t_out = std::min(t_out, b);
  }
  return t_in <= t_out && t_in > 0.0 ? t_in : kNoHit;
}

double hit_pole(const Pole& pole, const Eigen::Vector3d& d, double ground) {
  // |t d_xy - p|^2 = r^2 in the horizontal plane
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-12) return kNoHit;
  const double b = -2.0 * (d.x() * pole.x + d.y() * pole.y);
  const double c = pole.x * pole.x + pole.y * pole.y - pole.radius * pole.radius;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kNoHit;
  const double t = (-b - std::sqrt(disc)) / (2.0 * a);
  const double z = t * d.z();
  return t > 0.0 && z >= ground && z <= pole.top ? t : kNoHit;
}

std::array<double, 64> hdl64_elevations_degrees() {
  std::array<double, 64> e{};
  for (int b = 0; b < 32; ++b) e[b] = 2.0 - (2.0 + 8.33) * b / 31.0;           // upper block, ~1/3 deg
  for (int b = 0; b < 32; ++b) e[32 + b] = -8.83 - (24.33 - 8.83) * b / 31.0;  // lower block, ~1/2 deg
  return e;
}

}  // namespace

SweepInput simulated_input(std::uint64_t seed) { return synthetic_scan(seed); }

SweepInput synthetic_scan(std::uint64_t seed) {
  constexpr double kGround = -1.73, kMaxRange = 80.0, kNoise = 0.02;
  constexpr int kColumns = 1024;
  std::vector<Box> boxes = {
      // parked cars along both kerbs (1.8 x 4.2 x 1.5 m), a van, a low wall
      {{4.0, 3.2, kGround}, {8.2, 5.0, kGround + 1.5}},     {{11.0, 3.3, kGround}, {15.2, 5.1, kGround + 1.5}},
      {{-9.0, 3.1, kGround}, {-4.8, 4.9, kGround + 1.5}},   {{6.0, -5.0, kGround}, {10.2, -3.2, kGround + 1.5}},
      {{-14.0, -5.2, kGround}, {-8.5, -3.1, kGround + 2.4}}, {{20.0, -6.0, kGround}, {30.0, -5.7, kGround + 0.8}},
  };
  // facades at y = +-9 m, 12 m high, with 4 m gaps every 16 m
  for (int side = -1; side <= 1; side += 2) {
    for (double x0 = -60.0; x0 < 60.0; x0 += 16.0) {
      const double y0 = side > 0 ? 9.0 : -9.6, y1 = y0 + 0.6;
      boxes.push_back({{x0, y0, kGround}, {x0 + 12.0, y1, kGround + 12.0}});
    }
  }
  const std::vector<Pole> poles = {{2.0, 2.6, 0.12, 4.0}, {-6.0, -2.8, 0.12, 4.0}, {16.0, 2.6, 0.12, 4.0},
                                   {-20.0, 2.7, 0.15, 5.0}, {12.0, -2.9, 0.3, 3.0}};
  const auto elevations = hdl64_elevations_degrees();
  perturb::Rng rng(seed);
  std::vector<Eigen::Vector3f> points;
  std::vector<int> rings;
  for (int beam = 0; beam < 64; ++beam) {
    const double el = elevations[beam] * std::numbers::pi / 180.0;
    for (int c = 0; c < kColumns; ++c) {
      const double az = -std::numbers::pi + 2.0 * std::numbers::pi * (c + 0.5) / kColumns;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      double t = d.z() < 0.0 ? kGround / d.z() : kNoHit;
      for (const Box& box : boxes) t = std::min(t, hit_box(box, d));
      for (const Pole& pole : poles) t = std::min(t, hit_pole(pole, d, kGround));
      const double noise = kNoise * rng.normal();  // drawn for every ray: the scene never shifts the stream
      if (!(t <= kMaxRange)) continue;
      points.push_back(((t + noise) * d).cast<float>());
      rings.push_back(beam);
    }
  }
  SweepInput out;
  out.name = "simulate:synthetic_scan";
  out.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.points.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  out.rings = std::move(rings);
  out.rings_source = "simulated";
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
