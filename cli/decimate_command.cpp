// `pcdist decimate IN OUT [--keep even|odd]`: the 2x task's low-resolution scan, every second ring.
// The output keeps the input's firing order and extras plus a "ring" column (.ply .pcd .xyz); a .bin
// output has --fields floats per point like the input (KITTI: x y z reflectance, so readers recompute
// the rings from the firing order, numbered 0 .. kept-1 instead of the input's ids).

#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct DecimateArgs {
  std::string in, out;
  std::string keep = "even";
  std::string rings = "auto";
  std::string beams = "hdl64";
  int fields = 4;
};

void run(const DecimateArgs& args) {
  if (args.keep != "even" && args.keep != "odd") throw UsageError(fmt::format("--keep must be even or odd, got '{}'", args.keep));
  if (args.fields < 3) throw UsageError(fmt::format("--fields must be >= 3, got {}", args.fields));
  const auto source = lidar::parse_ring_source(args.rings);
  const auto table = lidar::beam_table_by_name(args.beams);
  (void)lidar::format_from_path(args.out);  // unknown output extension: fail before any work
  lidar::ReadOptions options;
  options.bin_fields = args.fields;
  const lidar::PointFile file = lidar::read_point_file(args.in, options);
  const auto rings = lidar::assign_rings(file, source, table);
  const auto out = lidar::decimate(file, rings.ring, lidar::parse_keep_rings(args.keep));
  lidar::write_point_file(args.out, out, {.bin_fields = args.fields});
  fmt::print(stderr, "decimate: kept {} of {} points ({} rings, {} kept) -> {}\n", out.points.rows(), file.points.rows(), rings.rings,
             args.keep, args.out);
}

}  // namespace

void add_decimate_command(CLI::App& app) {
  auto args = std::make_shared<DecimateArgs>();
  CLI::App* cmd = app.add_subcommand("decimate", "Keep every second ring (the 2x upsampling task's low-resolution input)");
  cmd->add_option("IN", args->in, "Input point file")->required();
  cmd->add_option("OUT", args->out,
                  "Output point file: .ply .pcd .xyz (the input's extras + a ring column) or .bin (--fields floats "
                  "per point, like the input)")
      ->required();
  cmd->add_option("--keep", args->keep, "Rings to keep: even or odd")->capture_default_str();
  cmd->add_option("--rings", args->rings, "Ring ids from: auto (ring column, else firing order), column, order, elevation")
      ->capture_default_str();
  cmd->add_option("--beams", args->beams, "Beam table for --rings elevation (hdl64, waymo64, hdl32)")->capture_default_str();
  cmd->add_option("--fields", args->fields, "Floats per point in .bin files, read and written (KITTI 4, nuScenes 5)")
      ->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
