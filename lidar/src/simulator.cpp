#include "pcdist/lidar/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sim_random.hpp"

namespace pcdist::lidar {

PointFile Scan::to_point_file(bool only_intensity) const {
  PointFile f;
  f.points = points;
  const Eigen::Index n = points.rows();
  if (only_intensity) {
    f.extra_names = {"intensity"};
    f.extras.resize(n, 1);
  } else {
    f.extra_names = {"intensity", "ring", "column"};
    f.extras.resize(n, 3);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    f.extras(i, 0) = intensity[k];
    if (!only_intensity) {
      f.extras(i, 1) = static_cast<float>(ring[k]);
      f.extras(i, 2) = static_cast<float>(column[k]);
    }
  }
  return f;
}

Scan simulate(const SensorModel& sensor, const Scene& scene, const SimulationOptions& options) {
  validate(sensor);
  const int beams = sensor.beams(), columns = sensor.columns;
  const double two_pi = 2.0 * std::numbers::pi;
  const Eigen::Vector3d origin(0.0, 0.0, sensor.mount_height_m);

  // candidate shapes per column: xy bounding circle overlaps the column's azimuth wedge
  std::vector<std::vector<int>> candidates(static_cast<std::size_t>(columns));
  const double half_step = std::numbers::pi / columns;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const Eigen::Vector3d bc = scene.shapes[i].bounding_circle();
    const double dist = std::hypot(bc.x(), bc.y()), r = bc.z() + 1e-6;
    if (dist - r > sensor.max_range_m) continue;
    if (dist <= r) {
      for (auto& c : candidates) c.push_back(static_cast<int>(i));
      continue;
    }
    // azimuth in the sensor frame = scene azimuth - sensor yaw
    const double centre = std::atan2(bc.y(), bc.x()) - scene.sensor_yaw_rad, spread = std::asin(r / dist) + half_step;
    const double first = (centre - spread) / two_pi * columns - 0.5;  // inverse of azimuth_of_column
    const double last = (centre + spread) / two_pi * columns - 0.5;
    const int c0 = static_cast<int>(std::floor(first)), c1 = static_cast<int>(std::ceil(last));
    for (int c = c0; c <= c1 && c < c0 + columns; ++c)
      candidates[static_cast<std::size_t>(((c % columns) + columns) % columns)].push_back(static_cast<int>(i));
  }

  // per-beam dropout rates around the sensor's mean, from the noise seed
  std::vector<double> beam_drop(static_cast<std::size_t>(beams));
  {
    detail::SimRng rng(options.seed ^ 0xB0B0ull);
    for (auto& p : beam_drop) p = sensor.beam_dropout * rng.uniform(0.2, 1.8);
  }

  std::vector<double> ce(static_cast<std::size_t>(beams)), se(ce.size());
  for (int b = 0; b < beams; ++b) {
    ce[static_cast<std::size_t>(b)] = std::cos(sensor.elevation_rad[static_cast<std::size_t>(b)]);
    se[static_cast<std::size_t>(b)] = std::sin(sensor.elevation_rad[static_cast<std::size_t>(b)]);
  }
  std::vector<double> ca(static_cast<std::size_t>(columns)), sa(ca.size()), cw(ca.size()), sw(ca.size());
  for (int c = 0; c < columns; ++c) {
    const double a = sensor.azimuth_of_column(c);
    ca[static_cast<std::size_t>(c)] = std::cos(a);
    sa[static_cast<std::size_t>(c)] = std::sin(a);
    cw[static_cast<std::size_t>(c)] = std::cos(a + scene.sensor_yaw_rad);
    sw[static_cast<std::size_t>(c)] = std::sin(a + scene.sensor_yaw_rad);
  }

  Scan scan;
  scan.rays = static_cast<std::size_t>(beams) * static_cast<std::size_t>(columns);
  scan.no_returns_per_ring.assign(static_cast<std::size_t>(beams), 0);
  std::vector<float> xyz;
  xyz.reserve(scan.rays * 3);
  scan.ring.reserve(scan.rays);
  scan.column.reserve(scan.rays);
  scan.intensity.reserve(scan.rays);
  const double t_min = sensor.min_range_m, t_max = sensor.max_range_m;
  for (int b = 0; b < beams; ++b) {
    const auto bu = static_cast<std::size_t>(b);
    for (int c = 0; c < columns; ++c) {
      const auto cu = static_cast<std::size_t>(c);
      const Ray ray{origin, Eigen::Vector3d(ce[bu] * cw[cu], ce[bu] * sw[cu], se[bu])};
      const auto hit = scene.cast(ray, t_min, t_max, candidates[cu]);
      bool keep = hit.has_value();
      float inten = 0.0f;
      double range = 0.0;
      if (keep) {
        detail::SimRng rng = detail::ray_rng(options.seed, b, c);
        const double cos_inc = std::abs(hit->normal.dot(ray.direction));
        inten = static_cast<float>(std::clamp(hit->reflectance * (0.35 + 0.65 * cos_inc), 0.0, 1.0));
        range = hit->t + (options.noise ? sensor.range_noise_m * rng.normal() : 0.0);
        if (options.dropout) {
          const double strength = hit->reflectance * cos_inc * std::pow(sensor.strength_reference_m / hit->t, 2);
          if (strength < sensor.min_return_strength || rng.chance(beam_drop[bu])) keep = false;
        }
        if (range <= t_min || range > t_max) keep = false;
      }
      if (!keep) {
        ++scan.no_returns_per_ring[bu];
        continue;
      }
      xyz.push_back(static_cast<float>(range * ce[bu] * ca[cu]));
      xyz.push_back(static_cast<float>(range * ce[bu] * sa[cu]));
      xyz.push_back(static_cast<float>(range * se[bu]));
      scan.ring.push_back(b);
      scan.column.push_back(c);
      scan.intensity.push_back(inten);
    }
  }
  const auto n = static_cast<Eigen::Index>(scan.ring.size());
  scan.points = Eigen::Map<const Cloud>(xyz.data(), n, 3);
  scan.no_returns = scan.rays - scan.ring.size();
  return scan;
}

Scan simulate_street(const SensorModel& sensor, std::uint64_t seed) {
  return simulate(sensor, make_street(seed), SimulationOptions{.seed = seed});
}

}  // namespace pcdist::lidar
