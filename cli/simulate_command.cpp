// `pcdist simulate`: one revolution of the built-in lidar simulator over a seeded procedural street.

#include <cmath>
#include <cstdint>
#include <vector>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

namespace {

struct SimulateArgs {
  std::string sensor = "hdl64";
  std::uint64_t seed = 0;
  std::string out;
  bool no_noise = false;
  bool crop_kitti = false;
};

/// Keeps the points a KITTI sample scan would hold: the front camera's frustum (|y| < 0.86 x,
/// -z < 0.275 x) up to 80 m — the same crop `pcdist scanstats` applies.
lidar::Scan crop_like_kitti(const lidar::Scan& in) {
  lidar::Scan out = in;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < in.points.rows(); ++i) {
    const double x = in.points(i, 0), y = in.points(i, 1), z = in.points(i, 2);
    if (x > 0 && std::abs(y) < 0.86 * x && -z < 0.275 * x && in.points.row(i).norm() <= 80.0f) keep.push_back(i);
  }
  out.points.resize(static_cast<Eigen::Index>(keep.size()), 3);
  out.ring.clear();
  out.column.clear();
  out.intensity.clear();
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const auto i = keep[k];
    out.points.row(static_cast<Eigen::Index>(k)) = in.points.row(i);
    out.ring.push_back(in.ring[static_cast<std::size_t>(i)]);
    out.column.push_back(in.column[static_cast<std::size_t>(i)]);
    out.intensity.push_back(in.intensity[static_cast<std::size_t>(i)]);
  }
  return out;
}

void run(const SimulateArgs& a) {
  if (a.out.empty()) throw UsageError("--out FILE is required (.bin .ply .xyz)");
  const lidar::SensorModel sensor = lidar::sensor_by_name(a.sensor);
  const auto format = lidar::format_from_path(a.out);
  if (format != lidar::FileFormat::bin && format != lidar::FileFormat::ply && format != lidar::FileFormat::xyz)
    throw UsageError(fmt::format("{}: cannot write {} files (write .bin, .ply or .xyz)", a.out, lidar::to_string(format)));
  const lidar::Scene scene = lidar::make_street(a.seed);
  lidar::SimulationOptions options;
  options.seed = a.seed;
  options.noise = !a.no_noise;
  lidar::Scan scan = lidar::simulate(sensor, scene, options);
  if (a.crop_kitti) scan = crop_like_kitti(scan);
  // .bin holds x y z + one float (KITTI layout); .ply/.xyz also carry ring and column
  lidar::write_point_file(a.out, scan.to_point_file(format == lidar::FileFormat::bin), format);
  fmt::print("simulate: {} seed {}: {} points, {} no-returns of {} rays ({} shapes) -> {}\n", sensor.name, a.seed,
             scan.points.rows(), scan.no_returns, scan.rays, scene.shapes.size(), a.out);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one lidar scan of a seeded procedural street");
  cmd->add_option("--sensor", args->sensor, "Sensor: hdl64 (KITTI-like), waymo64 or hdl32 (nuScenes-like, 32 beams)")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Scene and noise seed")->capture_default_str();
  cmd->add_option("--out", args->out, "Output file: .bin (x y z intensity), .ply or .xyz (+ ring, column)");
  cmd->add_flag("--no-noise", args->no_noise, "Exact ranges (no Gaussian range noise)");
  cmd->add_flag("--crop-kitti", args->crop_kitti, "Keep only the KITTI samples' front-camera frustum, up to 80 m");
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
