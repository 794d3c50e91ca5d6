// `pcdist decimate IN OUT [--keep even|odd] [--factor 2|4|8]`: the k x task's low-resolution scan, every k-th ring.
// The output keeps the input's firing order and extras plus a "ring" column (.ply .pcd .xyz); a .bin
// output has --fields floats per point like the input (KITTI: x y z reflectance, so readers recompute
// the rings from the firing order, numbered 0 .. kept-1 instead of the input's ids).

#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/decimation.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct DecimateArgs {
  std::string in, out;
  std::string keep = "even";
  std::string rings = "auto";
  std::string beams = "hdl64";
  int factor = 2;
  PointReadFlags read;
};

void run(const DecimateArgs& args) {
  if (args.keep != "even" && args.keep != "odd") throw UsageError(fmt::format("--keep must be even or odd, got '{}'", args.keep));
  if (args.read.fields < 3) throw UsageError(fmt::format("--fields must be >= 3, got {}", args.read.fields));
  if (args.factor != 2 && args.factor != 4 && args.factor != 8) throw UsageError(fmt::format("--factor must be 2, 4 or 8, got {}", args.factor));
  const auto source = lidar::parse_ring_source(args.rings);
  const auto table = lidar::beam_table_by_name(args.beams);
  (void)lidar::format_from_path(args.out);  // unknown output extension: fail before any work
  const lidar::ReadOptions options = read_options(args.read, "decimate");
  const lidar::PointFile file = lidar::read_point_file(args.in, options);
  const auto rings = lidar::assign_rings(file, source, table);
  const auto out = lidar::decimate(file, rings.ring, lidar::parse_keep_rings(args.keep), args.factor);
  lidar::write_point_file(args.out, out, {.bin_fields = args.read.fields});
  if (args.factor == 2) {
    fmt::print(stderr, "decimate: kept {} of {} points ({} rings, {} kept) -> {}\n", out.points.rows(), file.points.rows(), rings.rings,
               args.keep, args.out);
  } else {
    fmt::print(stderr, "decimate: kept {} of {} points ({} rings, ring ids = {} mod {} kept) -> {}\n", out.points.rows(),
               file.points.rows(), rings.rings, args.keep == "even" ? 0 : 1, args.factor, args.out);
  }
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
  cmd->add_option("--keep", args->keep, "Rings to keep: even (ring id mod factor = 0) or odd (= 1)")->capture_default_str();
  cmd->add_option("--factor", args->factor, "Keep one ring in FACTOR: 2, 4 or 8 (the 2x, 4x, 8x task)")->capture_default_str();
  cmd->add_option("--rings", args->rings, "Ring ids from: auto (ring column, else firing order), column, order, elevation")
      ->capture_default_str();
  cmd->add_option("--beams", args->beams, "Beam table for --rings elevation (hdl64, waymo64, hdl32)")->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files, read and written (KITTI 4, nuScenes 5)")
      ->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
