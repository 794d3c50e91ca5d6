// `pcdist upsample baseline --method duplicate|interp|midpoint IN OUT [--beams none|hdl64] [--rings ...]`:
// the non-learned rows of every upsampling table (RingBaselineUpsampler over lidar/ring_upsampling.hpp), on a
// whole low-resolution scan.

#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/ring_upsampling.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/upsampler/ring_baseline_upsampler.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct BaselineArgs {
  std::string in, out;
  std::string method;
  std::string beams = "none";
  std::string rings = "auto";
  double depth_tolerance = lidar::RingUpsampleOptions{}.depth_tolerance;
  double window_deg = lidar::RingUpsampleOptions{}.azimuth_window_rad * 180.0 / std::numbers::pi;
  int factor = 2;
  PointReadFlags read;
};

lidar::RingUpsampleOptions options_of(const BaselineArgs& a) {
  lidar::RingUpsampleOptions o;
  try {
    o.method = lidar::parse_upsample_method(a.method);
  } catch (const std::invalid_argument&) {
    throw UsageError(fmt::format("--method must be duplicate, interp or midpoint, got '{}'", a.method));
  }
  if (!(a.depth_tolerance >= 0.0 && a.depth_tolerance < 1.0))
    throw UsageError(fmt::format("--depth-tolerance must be in [0, 1), got {}", a.depth_tolerance));
  if (!(a.window_deg > 0.0 && a.window_deg <= 180.0))
    throw UsageError(fmt::format("--azimuth-window must be in (0, 180] degrees, got {}", a.window_deg));
  if (a.factor != 2 && a.factor != 4 && a.factor != 8) throw UsageError(fmt::format("--factor must be 2, 4 or 8, got {}", a.factor));
  o.factor = a.factor;
  o.depth_tolerance = a.depth_tolerance;
  o.azimuth_window_rad = a.window_deg * std::numbers::pi / 180.0;
  return o;
}

/// The output file: the input's points and extras (a new point copies its source point's), ring ids last.
lidar::PointFile output_file(const lidar::PointFile& in, const lidar::RingUpsampling& up) {
  lidar::PointFile out;
  out.points = up.points;
  std::vector<Eigen::Index> columns;
  for (std::size_t c = 0; c < in.extra_names.size(); ++c)
    if (in.extra_names[c] != "ring") { out.extra_names.push_back(in.extra_names[c]); columns.push_back(static_cast<Eigen::Index>(c)); }
  out.extra_names.push_back("ring");
  out.extras.resize(up.points.rows(), static_cast<Eigen::Index>(out.extra_names.size()));
  for (Eigen::Index k = 0; k < up.points.rows(); ++k) {
    const Eigen::Index source = up.source[static_cast<std::size_t>(k)];
    for (std::size_t c = 0; c < columns.size(); ++c) out.extras(k, static_cast<Eigen::Index>(c)) = in.extras(source, columns[c]);
    out.extras(k, out.extras.cols() - 1) = static_cast<float>(up.ring[static_cast<std::size_t>(k)]);
  }
  return out;
}

void run(const BaselineArgs& a) {
  lidar::RingUpsampleOptions o = options_of(a);
  if (a.read.fields < 3) throw UsageError(fmt::format("--fields must be >= 3, got {}", a.read.fields));
  const auto source = lidar::parse_ring_source(a.rings);
  const bool with_table = a.beams != "none";
  lidar::BeamTable table;
  try {
    table = lidar::beam_table_by_name(with_table ? a.beams : "hdl64");
  } catch (const std::invalid_argument&) {
    throw UsageError(fmt::format("--beams must be none, hdl64, waymo64 or hdl32, got '{}'", a.beams));
  }
  if (with_table) o.beams = &table;
  (void)lidar::format_from_path(a.out);  // unknown output extension: fail before any work
  const lidar::ReadOptions read = read_options(a.read, "upsample baseline");
  const lidar::PointFile in = lidar::read_point_file(a.in, read);
  const auto rings = lidar::assign_rings(in, source, table);
  const auto up = upsampler::RingBaselineUpsampler(o).upsample_rings(in.points, rings.ring);
  lidar::WriteOptions write;
  write.bin_fields = a.read.fields;  // a .bin out has the layout of the .bin in (KITTI in, KITTI out)
  lidar::write_point_file(a.out, output_file(in, up), write);
  const std::string detail =
      o.method == lidar::UpsampleMethod::duplicate
          ? (o.factor == 2 ? std::string("every point twice") : fmt::format("every point {} times", o.factor))
          : fmt::format("{} new: {} interpolated, {} at depth jumps ({}), {} skipped in gaps", up.new_points, up.interpolated,
                        up.discontinuities, o.method == lidar::UpsampleMethod::interp ? "kept at the upper range" : "skipped", up.gaps);
  fmt::print(stderr, "upsample baseline {}: {} -> {} points ({} rings; {}) -> {}\n", a.method, in.points.rows(), up.points.rows(),
             up.kept_rings, detail, a.out);
}

}  // namespace

void add_upsample_baseline_command(CLI::App& app) {
  auto args = std::make_shared<BaselineArgs>();
  CLI::App* up = app.get_subcommand("upsample");
  CLI::App* cmd = up->add_subcommand("baseline", "Non-learned 2x ring upsampling of a whole scan: duplicate, interp or midpoint");
  cmd->add_option("--method", args->method, "duplicate (every point twice), interp (range interpolation), midpoint")->required();
  cmd->add_option("IN", args->in, "Low-resolution scan (e.g. from `pcdist decimate`)")->required();
  cmd->add_option("OUT", args->out, "Output scan (.bin .ply .pcd .xyz): the input's extras and a ring column (.bin: --fields floats)")->required();
  cmd->add_option("--beams", args->beams,
                  "none: new rings' elevations fitted from the scan; hdl64, waymo64 or hdl32: from the table (ring ids must be the "
                  "original beam ids); also the table of --rings elevation (hdl64 when none)")
      ->capture_default_str();
  cmd->add_option("--rings", args->rings, "Ring ids from: auto (ring column, else firing order), column, order, elevation")
      ->capture_default_str();
  cmd->add_option("--depth-tolerance", args->depth_tolerance, "Relative tolerance of the depth-jump test")->capture_default_str();
  cmd->add_option("--azimuth-window", args->window_deg, "Degrees: farther from the ring below is a gap")->capture_default_str();
  cmd->add_option("--factor", args->factor, "The k x task: k - 1 new rings between kept rings (2, 4, 8; duplicate: k copies)")
      ->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files, read and written (KITTI 4, nuScenes 5)")->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
