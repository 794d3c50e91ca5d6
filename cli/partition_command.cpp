// `pcdist partition LOW IN --points P --out DIR`: cuts IN (a ground-truth scan, an upsampled scan, or LOW
// itself) along the non-overlapping patches of the low-resolution scan LOW (lidar/patch_partition.hpp: floor(N / P)
// patches of P points of LOW): every point of IN goes to the patch of its nearest LOW point, and patch k is
// written to DIR/<stem of IN>_<k>.ply (IN's order kept; points whose nearest LOW point is in no patch are left
// out). With --rings, IN's ring ids (found on the whole scan) are written as a "ring" column. The native patch
// protocol: `pcdist upsample run --native-patches P` writes a patch network's predictions for the same patches.

#include <filesystem>
#include <memory>
#include <utility>

#include <fmt/format.h>

#include "commands.hpp"
#include "pcdist/lidar/patch_partition.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "point_read_flags.hpp"
#include "ring_column.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct PartitionArgs {
  std::string low, in, out;
  long points = 4096;
  std::string rings = "none";
  std::string beams = "hdl64";
  PointReadFlags read;  // --fields, --ring-field, --range-image
};

void run(const PartitionArgs& args) {
  if (args.points < 1) throw UsageError(fmt::format("--points must be >= 1, got {}", args.points));
  if (args.out.empty()) throw UsageError("--out DIR is required");
  const bool with_rings = args.rings != "none";
  const auto source = with_rings ? lidar::parse_ring_source(args.rings) : lidar::RingSource::automatic;
  const lidar::ReadOptions options = read_options(args.read, "partition");
  const lidar::PointFile low = lidar::read_point_file(args.low, options);
  const lidar::PointFile in = lidar::read_point_file(args.in, options);
  const auto partition = lidar::partition_patches(low.points, args.points, args.points);
  const std::vector<int> patch = lidar::patch_of_nearest(low.points, partition, in.points);
  std::vector<int> ring;
  if (with_rings) ring = lidar::assign_rings(in, source, lidar::beam_table_by_name(args.beams)).ring;

  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create: {}", args.out, ec.message()));
  const std::string stem = std::filesystem::path(args.in).stem().string();
  std::vector<std::vector<Eigen::Index>> rows(partition.patches.size());
  for (std::size_t i = 0; i < patch.size(); ++i)
    if (patch[i] >= 0) rows[static_cast<std::size_t>(patch[i])].push_back(static_cast<Eigen::Index>(i));
  std::size_t fewest = in.points.rows(), most = 0, kept = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    Cloud points(static_cast<Eigen::Index>(rows[k].size()), 3);
    for (std::size_t r = 0; r < rows[k].size(); ++r) points.row(static_cast<Eigen::Index>(r)) = in.points.row(rows[k][r]);
    lidar::PointFile f;
    if (with_rings) {
      f = with_ring_column(std::move(points), ring, rows[k]);
    } else {
      f.points = std::move(points);
    }
    lidar::write_point_file(std::filesystem::path(args.out) / fmt::format("{}_{}.ply", stem, k), f);
    fewest = std::min(fewest, rows[k].size());
    most = std::max(most, rows[k].size());
    kept += rows[k].size();
  }
  fmt::print("partition: {} -> {}/{}_0..{}.ply: {} patches of {}-{} points ({} of {} points in no patch)\n", args.in, args.out, stem,
             rows.size() - 1, rows.size(), fewest, most, static_cast<std::size_t>(in.points.rows()) - kept, in.points.rows());
}

}  // namespace

void add_partition_command(CLI::App& app) {
  auto args = std::make_shared<PartitionArgs>();
  CLI::App* cmd = app.add_subcommand("partition", "Cut a scan along the non-overlapping patches of a low-resolution scan "
                                                  "(the native patch protocol)");
  cmd->add_option("LOW", args->low, "Low-resolution scan whose points define the patches")->required();
  cmd->add_option("IN", args->in, "Scan to cut: the ground truth, an upsampled scan, or LOW")->required();
  cmd->add_option("--points", args->points, "LOW points per patch (the paper's protocol: 4096, 8192 ground-truth points)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder: <stem of IN>_<k>.ply per patch")->required();
  cmd->add_option("--rings", args->rings, "none, or write IN's ring ids from: auto, column, order, elevation")->capture_default_str();
  cmd->add_option("--beams", args->beams, "Beam table for --rings elevation")->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files")->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
