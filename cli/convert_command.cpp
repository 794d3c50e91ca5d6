// `pcdist convert IN OUT [--to-range-image SENSOR_OR_JSON]`: a point file (or, with --range-image, a range image)
// written in another format, or projected into an H x W range image (.npy float32, metres, 0 = no return).

#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/range_projection.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct ConvertArgs {
  std::string in, out;
  std::string to_range_image;
  int out_fields = 0;  // 0: --fields
  PointReadFlags read;
};

void run(const ConvertArgs& a) {
  const auto read = read_options(a.read, "convert");
  if (!a.to_range_image.empty()) {
    if (lidar::format_from_path(a.out) != lidar::FileFormat::npy)
      throw UsageError(fmt::format("--to-range-image writes a .npy range image; OUT {} is not .npy", a.out));
    const auto projection = lidar::range_projection(a.to_range_image);
    const auto file = lidar::read_point_file(a.in, read);
    const auto image = lidar::project_to_range_image(file.points, projection);
    lidar::write_range_image(a.out, image);
    fmt::print(stderr,
               "convert: {} points -> {} x {} range image ({}), {} pixels hit, {} points in an occupied pixel (nearer kept), {} "
               "outside the beams, {} beyond {} m or at 0 m -> {}\n",
               image.points, image.height, image.width, projection.beams.name, image.hits(), image.collisions, image.outside,
               image.beyond_range, projection.beams.max_range_m, a.out);
    return;
  }
  if (a.out_fields != 0 && a.out_fields < 3) throw UsageError(fmt::format("--out-fields must be >= 3, got {}", a.out_fields));
  (void)lidar::format_from_path(a.out);  // unknown output extension: fail before any work
  const auto file = lidar::read_point_file(a.in, read);
  lidar::write_point_file(a.out, file, {.bin_fields = a.out_fields != 0 ? a.out_fields : a.read.fields});
  fmt::print(stderr, "convert: {} points -> {}\n", file.points.rows(), a.out);
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "Write a point file in another format, or project it into a range image (.npy)");
  cmd->add_option("IN", args->in, "Input point file (a .npy range image with --range-image)")->required();
  cmd->add_option("OUT", args->out, "Output: .bin .ply .pcd .xyz points, or a .npy range image with --to-range-image")->required();
  cmd->add_option("--to-range-image", args->to_range_image,
                  "Project into the H x W range image of this projection: kitti (64 x 1024), hdl64, waymo64, hdl32 or a JSON beam table");
  cmd->add_option("--out-fields", args->out_fields, "Floats per point of a .bin output (default: --fields)");
  add_point_read_flags(cmd, args->read);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
