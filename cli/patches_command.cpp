// `pcdist patches IN --points N --count K --out DIR [--seed S]`: K aligned (low, full) patch pairs
// low_K / full_K (metres, --ext xyz ply pcd or bin) and patches.json with each pair's centre, scale and
// indices. Patch files carry each point's ring id as a "ring" column, except .bin: x y z 0 (the KITTI
// layout, no reflectance), whose ring ids are lost (a patch spans too little azimuth for the firing-order
// split to find them again).

#include <filesystem>
#include <fstream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/lidar/patches.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/provenance.hpp"
#include "point_read_flags.hpp"
#include "ring_column.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct PatchesArgs {
  std::string in, out;
  long points = 2048;
  int count = 1;
  std::uint64_t seed = 0;
  std::string keep = "even";
  std::string rings = "auto";
  std::string beams = "hdl64";
  std::string ext = "xyz";
  PointReadFlags read;  // --fields, --ring-field, --range-image
};

void run(const PatchesArgs& args) {
  if (args.points < 1) throw UsageError(fmt::format("--points must be >= 1, got {}", args.points));
  if (args.count < 1) throw UsageError(fmt::format("--count must be >= 1, got {}", args.count));
  if (args.keep != "even" && args.keep != "odd") throw UsageError(fmt::format("--keep must be even or odd, got '{}'", args.keep));
  if (args.ext != "xyz" && args.ext != "ply" && args.ext != "pcd" && args.ext != "bin")
    throw UsageError(fmt::format("--ext must be xyz, ply, pcd or bin, got '{}'", args.ext));
  if (args.out.empty()) throw UsageError("--out DIR is required");
  const auto source = lidar::parse_ring_source(args.rings);
  const auto table = lidar::beam_table_by_name(args.beams);
  const lidar::ReadOptions options = read_options(args.read, "patches");
  const lidar::PointFile file = lidar::read_point_file(args.in, options);
  const auto rings = lidar::assign_rings(file, source, table);
  const lidar::PatchOptions po{.points = args.points, .keep = lidar::parse_keep_rings(args.keep), .seed = args.seed};
  const auto patches = lidar::extract_patches(file.points, rings.ring, po, args.count);

  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create: {}", args.out, ec.message()));
  nlohmann::json index;
  index["input"] = args.in;
  index["points_low"] = args.points;
  index["points_full"] = 2 * args.points;
  index["seed"] = args.seed;
  index["keep"] = args.keep;
  index["rings"] = rings.rings;
  index["method"] = "centre: seeded kept-ring point; low = n nearest kept-ring points; full = low + n nearest dropped-ring points";
  index["patches"] = nlohmann::json::array();
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const auto& p = patches[k];
    const std::string low = fmt::format("low_{}.{}", k, args.ext), full = fmt::format("full_{}.{}", k, args.ext);
    auto write = [&](const std::string& name, const Cloud& c, const std::vector<Eigen::Index>& idx) {
      lidar::write_point_file(std::filesystem::path(args.out) / name, with_ring_column(c, rings.ring, idx));
    };
    write(low, p.low, p.low_index);
    write(full, p.full, p.full_index);
    index["patches"].push_back({{"low", low},
                                {"full", full},
                                {"centre", {p.centre[0], p.centre[1], p.centre[2]}},
                                {"scale", p.scale},
                                {"centre_point", p.centre_index},
                                {"low_radius", p.low_radius},
                                {"dropped_radius", p.dropped_radius},
                                {"low_index", p.low_index},
                                {"full_index", p.full_index}});
  }
  std::ofstream json(std::filesystem::path(args.out) / "patches.json");
  index["provenance"] = provenance(args.seed);
  json << index.dump(2) << '\n';
  if (!json) throw std::runtime_error(fmt::format("{}: cannot write patches.json", args.out));
  fmt::print(stderr, "patches: {} pairs of {} / {} points -> {}\n", patches.size(), args.points, 2 * args.points, args.out);
}

}  // namespace

void add_patches_command(CLI::App& app) {
  auto args = std::make_shared<PatchesArgs>();
  CLI::App* cmd = app.add_subcommand("patches", "Seeded, aligned low/full-resolution patch pairs for 2x ring upsampling");
  cmd->add_option("IN", args->in, "Input scan")->required();
  cmd->add_option("--points", args->points, "Low patch size n (full: 2n); paper: 2048, eval 4096")->capture_default_str();
  cmd->add_option("--count", args->count, "Number of pairs K")->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option("--seed", args->seed, "Seed of the patch centres")->capture_default_str();
  cmd->add_option("--keep", args->keep, "Rings of the low-resolution scan: even or odd")->capture_default_str();
  cmd->add_option("--rings", args->rings, "Ring ids from: auto, column, order, elevation")->capture_default_str();
  cmd->add_option("--beams", args->beams, "Beam table for --rings elevation")->capture_default_str();
  cmd->add_option("--ext", args->ext, "Patch file format: xyz, ply, pcd (with a ring column) or bin (x y z 0)")->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files")->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
