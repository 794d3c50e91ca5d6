// `pcdist info FILE...`: points, bounds, extras, rings (the file's "ring" column if it has one, else
// the firing order: lidar::assign_rings' automatic source); with --beams, the rings found by firing order
// and by calibrated elevation binning, both matched to the table, and their agreement.
// JSON "rings" counts the rings that hold points, "ring_points" has the points of ring id 0, 1, ...
// (a column may skip ids, e.g. a decimated scan's even rings: those ids have 0 points), "ring_method"
// says "column" or "firing_order".
// Several files: JSON {"files": [...], "total": {...}} (scripts/ring_agreement.sh writes
// results/lidar/ring_agreement.json this way).

#include <algorithm>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/provenance.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct InfoArgs {
  std::vector<std::string> files;
  std::string format = "table";
  PointReadFlags read;  // --fields, --ring-field, --range-image
  std::string beams;
};

/// lidar::assign_rings' automatic source; a bad ring column is an error naming the file.
lidar::RingAssignment rings_of(const lidar::PointFile& file, const std::string& path) {
  try {
    return lidar::assign_rings(file, lidar::RingSource::automatic);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
}

nlohmann::json info_of(const std::string& path, const InfoArgs& args, Eigen::Index& points_total, Eigen::Index& same_total) {
  lidar::ReadOptions options = read_options(args.read, "info");
  const lidar::PointFile file = lidar::read_point_file(path, options);
  const Cloud& p = file.points;
  nlohmann::json j;
  j["path"] = path;
  j["points"] = p.rows();
  j["extras"] = file.extra_names;
  const Eigen::RowVector3f lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
  j["bounds"] = {{"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}};
  const bool from_column = std::find(file.extra_names.begin(), file.extra_names.end(), "ring") != file.extra_names.end();
  const lidar::RingAssignment rings = rings_of(file, path);
  j["rings"] = std::count_if(rings.points.begin(), rings.points.end(), [](Eigen::Index n) { return n > 0; });
  j["ring_points"] = rings.points;
  j["ring_method"] = from_column ? "column" : "firing_order";
  if (!args.beams.empty()) {
    const lidar::BeamTable table = lidar::beam_table_by_name(args.beams);
    lidar::RingAssignment order = lidar::rings_from_firing_order(p);
    if (order.rings > table.beams()) {
      throw std::runtime_error(fmt::format("{}: firing order finds {} rings, more than the {} beams of {}", path, order.rings,
                                           table.beams(), table.name));
    }
    order = lidar::with_beams(p, order, table);
    const auto elevation = lidar::rings_from_elevation(p, table);
    const auto naive = lidar::rings_from_elevation(p, table, {.calibrate = false});
    const auto agree = lidar::ring_agreement(order, elevation);
    const auto naive_agree = lidar::ring_agreement(order, naive);
    points_total += agree.points;
    same_total += agree.same_beam;
    j["beams"] = {
        {"table", table.name},
        {"order_beams", order.beam},
        {"elevation_rings", elevation.rings},
        {"elevation_beams", elevation.beam},
        {"agreement",
         {{"points", agree.points},
          {"same_beam", agree.same_beam},
          {"beam_fraction", agree.beam_fraction},
          {"partition_fraction", agree.partition_fraction},
          {"naive_beam_fraction", naive_agree.beam_fraction}}},
    };
  }
  return j;
}

void print_table(const nlohmann::json& j) {
  fmt::print("file:    {}\npoints:  {}\nextras:  {}\n", j["path"].get<std::string>(), j["points"].get<long>(),
             fmt::join(j["extras"].get<std::vector<std::string>>(), " "));
  const auto lo = j["bounds"]["min"].get<std::vector<float>>(), hi = j["bounds"]["max"].get<std::vector<float>>();
  fmt::print("bounds:  x [{:.3f}, {:.3f}]  y [{:.3f}, {:.3f}]  z [{:.3f}, {:.3f}]\n", lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
  fmt::print("rings:   {} ({})\n", j["rings"].get<int>(), j["ring_method"] == "column" ? "ring column" : "firing order");
  if (j.contains("beams")) {
    const auto& b = j["beams"];
    const auto& a = b["agreement"];
    fmt::print("beams:   {}: elevation binning finds {} rings; agreement with firing order {:.5f} of points "
               "(partition {:.5f}; naive binning {:.4f})\n",
               b["table"].get<std::string>(), b["elevation_rings"].get<int>(), a["beam_fraction"].get<double>(),
               a["partition_fraction"].get<double>(), a["naive_beam_fraction"].get<double>());
  }
}

void run(const InfoArgs& args) {
  if (args.format != "table" && args.format != "json") throw UsageError(fmt::format("--format must be table or json, got '{}'", args.format));
  if (args.read.fields < 3) throw UsageError(fmt::format("--fields must be >= 3, got {}", args.read.fields));
  if (!args.beams.empty()) (void)lidar::beam_table_by_name(args.beams);  // fail before reading
  Eigen::Index points = 0, same = 0;
  std::vector<nlohmann::json> all;
  for (const auto& f : args.files) all.push_back(info_of(f, args, points, same));
  if (args.format == "json") {
    nlohmann::json out;
    if (all.size() == 1) {
      out = all.front();
    } else {
      out["files"] = all;
      out["total"] = {{"points", 0}};
      Eigen::Index n = 0;
      for (const auto& j : all) n += j["points"].get<Eigen::Index>();
      out["total"]["points"] = n;
      if (!args.beams.empty()) {
        out["total"]["same_beam"] = same;
        out["total"]["beam_fraction"] = points > 0 ? static_cast<double>(same) / static_cast<double>(points) : 0.0;
      }
      out["command"] = "pcdist info FILE... --format json" + (args.beams.empty() ? std::string() : " --beams " + args.beams);
    }
    out["provenance"] = provenance();
    std::cout << out.dump(2) << '\n';
  } else {
    for (std::size_t k = 0; k < all.size(); ++k) {
      if (k) fmt::print("\n");
      print_table(all[k]);
    }
  }
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Points, bounds and rings of point files (with --beams: ring agreement of two methods)");
  cmd->add_option("FILE", args->files, "Point files (.bin .ply .pcd .xyz .txt .npy)")->required();
  cmd->add_option("--format", args->format, "Output: table or json")->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files (KITTI 4, nuScenes 5)")->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->add_option("--beams", args->beams, "Beam table (hdl64, waymo64, hdl32): match rings to beams, compare with elevation binning");
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
