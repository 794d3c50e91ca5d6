// `pcdist render`: a bird's-eye / range-image picture of any scan, patch or upsampling result.

#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/render.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

namespace {

struct RenderArgs {
  std::string input, out, view = "both", color = "height";
  int width = 1024, height = 0;
  PointReadFlags read;  // --fields, --ring-field, --range-image
};

void run(const RenderArgs& a) {
  if (a.input.empty()) throw UsageError("FILE is required");
  if (a.out.empty()) throw UsageError("--out PNG is required");
  lidar::RenderOptions o;
  o.view = lidar::parse_render_view(a.view);
  o.color = lidar::parse_render_color(a.color);
  o.width = a.width;
  o.height = a.height;
  const lidar::ReadOptions ro = read_options(a.read, "render");
  const lidar::PointFile file = lidar::read_point_file(a.input, ro);
  const lidar::Image img = lidar::render_scan(file, o);
  lidar::write_png(a.out, img);
  fmt::print("render: {} ({} points) -> {} ({}x{})\n", a.input, file.points.rows(), a.out, img.width, img.height);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scan as a PNG: bird's-eye view and/or range image");
  cmd->add_option("FILE", args->input, "Point file (.bin .ply .pcd .xyz .txt .npy)");
  cmd->add_option("--out", args->out, "Output PNG");
  cmd->add_option("--view", args->view, "bev, range or both")->capture_default_str();
  cmd->add_option("--color", args->color, "height, ring or range")->capture_default_str();
  cmd->add_option("--width", args->width, "Image width in pixels")->capture_default_str();
  cmd->add_option("--height", args->height, "Image height in pixels (0: from the view)")->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files")->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
