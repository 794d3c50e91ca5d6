// `pcdist scanstats`: simulated scans against real KITTI scans, same crop, same statistics.
// Writes results/lidar/sim_vs_kitti.{json,md} and two CSVs that plots/sim_vs_kitti.gp draws.
//
// Ring ids for the real scans: their ring column (a format's "ring", or --ring-field K), else firing order
// (lidar::display_rings). The scans are the folder's .bin files (--fields floats per record), with --range-image
// its .npy range images too.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/render.hpp"
#include "pcdist/lidar/simulator.hpp"
#include "pcdist/provenance.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The KITTI samples are cropped to the front camera's frustum (measured on the eight scans):
// |y| < 0.86 x (about +-40.7 deg azimuth), -z < 0.275 x (the image's bottom edge), range <= 80 m.
constexpr double kTanHalfWidth = 0.86, kTanBottom = 0.275, kMaxRange = 80.0;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kRangeBins = 16;  // 5 m bins to 80 m

bool in_crop(double x, double y, double z) {
  return x > 0 && std::abs(y) < kTanHalfWidth * x && -z < kTanBottom * x && std::sqrt(x * x + y * y + z * z) <= kMaxRange;
}

/// Azimuth columns (of `columns` per revolution) whose rays at elevation e lie in the crop's frustum.
int expected_columns(double elevation, int columns) {
  int n = 0;
  for (int c = 0; c < columns; ++c) {
    const double a = (c + 0.5) * 2 * std::numbers::pi / columns;  // as SensorModel::azimuth_of_column
    if (in_crop(std::cos(elevation) * std::cos(a), std::cos(elevation) * std::sin(a), std::sin(elevation))) ++n;
  }
  return n;
}

struct ScanStats {
  std::map<int, int> points_per_ring;
  std::map<int, std::vector<double>> elevation, ground_x, az;
  std::vector<double> ranges;
  std::size_t points = 0;
};

/// Crops and gathers per-ring data. Ground points straight ahead: |y| < 1.5 m, z below -1.2 m.
ScanStats gather(const Cloud& pts, const std::vector<int>& ring) {
  ScanStats s;
  for (Eigen::Index i = 0; i < pts.rows(); ++i) {
    const double x = pts(i, 0), y = pts(i, 1), z = pts(i, 2);
    if (!in_crop(x, y, z)) continue;
    const int r = ring[static_cast<std::size_t>(i)];
    ++s.points;
    ++s.points_per_ring[r];
    s.elevation[r].push_back(std::atan2(z, std::hypot(x, y)));
    s.az[r].push_back(std::atan2(y, x));
    s.ranges.push_back(std::sqrt(x * x + y * y + z * z));
    if (std::abs(y) < 1.5 && z < -1.2) s.ground_x[r].push_back(x);
  }
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Ring ids re-numbered so the top ring seen in the crop is 0 (both data sets).
struct Summary {
  int scans = 0, rings = 0;
  double points_mean = 0, no_return_fraction = 0, range_median = 0;
  std::vector<double> points_per_ring, no_return_per_ring, elevation_deg, ground_x, spacing, range_fraction;
  double columns_per_rev = 0;
};

Summary summarise(const std::vector<ScanStats>& scans, int columns, const std::vector<double>* beam_elevation) {
  Summary out;
  out.scans = static_cast<int>(scans.size());
  out.columns_per_rev = columns;
  int rings = 0;
  for (const auto& s : scans)
    if (!s.points_per_ring.empty()) rings = std::max(rings, s.points_per_ring.rbegin()->first + 1);
  out.rings = rings;
  std::vector<double> all_r;
  out.range_fraction.assign(kRangeBins, 0.0);
  double expected_total = 0, points_total = 0;
  for (int r = 0; r < rings; ++r) {
    double pts = 0;
    std::vector<double> el, gx;
    for (const auto& s : scans) {
      if (auto it = s.points_per_ring.find(r); it != s.points_per_ring.end()) pts += it->second;
      if (auto it = s.elevation.find(r); it != s.elevation.end()) el.insert(el.end(), it->second.begin(), it->second.end());
      if (auto it = s.ground_x.find(r); it != s.ground_x.end() && it->second.size() >= 5) gx.push_back(median(it->second));
    }
    pts /= std::max(1, out.scans);
    const double e = beam_elevation ? (*beam_elevation)[static_cast<std::size_t>(r)] : median(el);
    const int expected = expected_columns(e, columns);
    out.points_per_ring.push_back(pts);
    out.no_return_per_ring.push_back(expected > 0 ? std::max(0.0, 1.0 - pts / expected) : 0.0);
    out.elevation_deg.push_back(e / kDeg);
    out.ground_x.push_back(median(gx));
    expected_total += expected;
    points_total += pts;
  }
  for (int r = 0; r + 1 < rings; ++r) out.spacing.push_back(out.ground_x[static_cast<std::size_t>(r)] - out.ground_x[static_cast<std::size_t>(r) + 1]);
  for (const auto& s : scans) {
    all_r.insert(all_r.end(), s.ranges.begin(), s.ranges.end());
    out.points_mean += static_cast<double>(s.points);
  }
  out.points_mean /= std::max(1, out.scans);
  for (const double r : all_r) out.range_fraction[static_cast<std::size_t>(std::clamp(static_cast<int>(r / 5.0), 0, kRangeBins - 1))] += 1;
  for (double& f : out.range_fraction) f /= static_cast<double>(std::max<std::size_t>(1, all_r.size()));
  out.range_median = median(all_r);
  out.no_return_fraction = expected_total > 0 ? std::max(0.0, 1.0 - points_total / expected_total) : 0.0;
  return out;
}

json nan_null(const std::vector<double>& v) {
  json a = json::array();
  for (const double x : v) a.push_back(std::isfinite(x) ? json(std::round(x * 1e4) / 1e4) : json(nullptr));
  return a;
}

json to_json(const Summary& s) {
  return {{"scans", s.scans}, {"rings_visible", s.rings}, {"points_mean", s.points_mean},
          {"columns_per_revolution", s.columns_per_rev}, {"no_return_fraction", s.no_return_fraction},
          {"range_median_m", s.range_median}, {"points_per_ring", nan_null(s.points_per_ring)},
          {"no_return_fraction_per_ring", nan_null(s.no_return_per_ring)}, {"elevation_deg_per_ring", nan_null(s.elevation_deg)},
          {"ground_x_m_per_ring", nan_null(s.ground_x)}, {"ground_ring_spacing_m", nan_null(s.spacing)},
          {"range_histogram", {{"bin_width_m", 5.0}, {"fraction", nan_null(s.range_fraction)}}}};
}

struct ScanstatsArgs {
  std::string kitti = "../shared/data/kitti", sensor = "hdl64", results = "results/lidar";
  int seeds = 8;
  std::uint64_t first_seed = 1;
  PointReadFlags read;  // --fields, --ring-field, --range-image
};

/// The flags of PointReadFlags that differ from their defaults, as they were given (for the "command" line).
std::string read_flags_text(const PointReadFlags& r) {
  std::string s;
  if (r.fields != 4) s += fmt::format(" --fields {}", r.fields);
  if (r.ring_field != -1) s += fmt::format(" --ring-field {}", r.ring_field);
  if (!r.range_image.empty()) s += fmt::format(" --range-image '{}'", r.range_image);
  return s;
}

std::string cell(double v, int prec = 2) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, prec) : "-"; }

void run(const ScanstatsArgs& a) {
  if (!fs::is_directory(a.kitti)) throw UsageError(fmt::format("{}: no such folder (the KITTI sample scans)", a.kitti));
  if (a.seeds < 1) throw UsageError("--seeds must be >= 1");
  const lidar::ReadOptions read = read_options(a.read, "scanstats");  // bad flags fail before any reading
  const bool range_images = read.range_image != nullptr;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(a.kitti))
    if (e.path().extension() == ".bin" || (range_images && e.path().extension() == ".npy")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw UsageError(fmt::format("{}: no .bin scans{}", a.kitti, range_images ? " or .npy range images" : ""));

  // KITTI: ring ids from the ring column, else firing order; effective columns per revolution from the median
  // azimuth step
  std::vector<ScanStats> real;
  std::vector<double> steps;
  std::size_t with_column = 0;  // scans whose rings come from their ring column
  for (const auto& f : files) {
    const lidar::PointFile pf = lidar::read_point_file(f, read);
    if (std::find(pf.extra_names.begin(), pf.extra_names.end(), "ring") != pf.extra_names.end()) ++with_column;
    std::vector<int> ring;
    try {
      ring = lidar::display_rings(pf);
    } catch (const std::runtime_error& e) {  // a ring column that does not hold ring ids
      throw std::runtime_error(fmt::format("{}: {}", f.string(), e.what()));
    }
    real.push_back(gather(pf.points, ring));
    for (auto& [r, az] : real.back().az)
      for (std::size_t i = 1; i < az.size(); ++i)
        if (az[i] > az[i - 1]) steps.push_back(az[i] - az[i - 1]);
  }
  const std::string ring_source = with_column == files.size() ? "the ring column"
                                  : with_column == 0          ? "firing order"
                                                              : "the ring column where a scan has one, else firing order";
  const int kitti_columns = static_cast<int>(std::lround(2 * std::numbers::pi / median(steps)));
  const lidar::SensorModel sensor = lidar::sensor_by_name(a.sensor);
  std::vector<ScanStats> sim;
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < a.seeds; ++k) {
    const std::uint64_t seed = a.first_seed + static_cast<std::uint64_t>(k);
    seeds.push_back(seed);
    const lidar::Scan scan = lidar::simulate(sensor, lidar::make_street(seed), {.seed = seed});
    sim.push_back(gather(scan.points, scan.ring));
  }
  const Summary ks = summarise(real, kitti_columns, nullptr);
  const Summary ss = summarise(sim, sensor.columns, &sensor.elevation_rad);

  const std::string command = fmt::format("pcdist scanstats --kitti {} --sensor {} --seeds {} --first-seed {} --results {}{} (lidar/tools/sim_vs_kitti.sh)",
                                          a.kitti, a.sensor, a.seeds, a.first_seed, a.results, read_flags_text(a.read));
  fs::create_directories(a.results);
  json j = {{"command", command},
            {"crop", {{"rule", "x > 0, |y| < 0.86 x, -z < 0.275 x, range <= 80 m (the KITTI samples' camera frustum)"}}},
            {"kitti", to_json(ks)},
            {"sim", to_json(ss)}};
  j["kitti"]["files"] = json::array();
  for (const auto& f : files) j["kitti"]["files"].push_back(f.filename().string());
  j["sim"]["sensor"] = sensor.name;
  j["sim"]["seeds"] = seeds;
  const fs::path base = fs::path(a.results) / "sim_vs_kitti";
  {
    std::ofstream out(base.string() + ".json");
    j["provenance"] = provenance(a.first_seed);
    out << j.dump(2) << '\n';
    if (!out) throw std::runtime_error(fmt::format("{}.json: cannot write", base.string()));
  }
  const std::size_t rings = static_cast<std::size_t>(std::max(ks.rings, ss.rings));
  const auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : std::nan(""); };
  {
    std::ofstream csv(base.string() + "_rings.csv");
    csv << "# ring kitti_points sim_points kitti_noreturn sim_noreturn kitti_elev_deg sim_elev_deg kitti_ground_x sim_ground_x kitti_spacing sim_spacing\n";
    for (std::size_t r = 0; r < rings; ++r)
      csv << fmt::format("{} {} {} {} {} {} {} {} {} {} {}\n", r, cell(at(ks.points_per_ring, r), 1), cell(at(ss.points_per_ring, r), 1),
                         cell(at(ks.no_return_per_ring, r), 4), cell(at(ss.no_return_per_ring, r), 4), cell(at(ks.elevation_deg, r), 3),
                         cell(at(ss.elevation_deg, r), 3), cell(at(ks.ground_x, r), 2), cell(at(ss.ground_x, r), 2),
                         cell(at(ks.spacing, r), 2), cell(at(ss.spacing, r), 2));
    std::ofstream rcsv(base.string() + "_range.csv");
    rcsv << "# bin_lo_m bin_hi_m kitti_fraction sim_fraction\n";
    for (int b = 0; b < kRangeBins; ++b)
      rcsv << fmt::format("{} {} {:.4f} {:.4f}\n", 5 * b, 5 * (b + 1), ks.range_fraction[static_cast<std::size_t>(b)],
                          ss.range_fraction[static_cast<std::size_t>(b)]);
  }
  std::ofstream md(base.string() + ".md");
  md << "# Simulated vs real KITTI scans\n\nMade by `" << command << "`.\n\n";
  md << fmt::format("Both cropped the same way: {}. KITTI: {} scans ({}); ring ids from {}. Simulator: sensor `{}`, "
                    "{} procedural streets (seeds {}..{}), ring = beam index.\n\n",
                    j["crop"]["rule"].get<std::string>(), files.size(), a.kitti, ring_source, sensor.name, a.seeds, a.first_seed,
                    a.first_seed + static_cast<std::uint64_t>(a.seeds) - 1);
  md << "| statistic | KITTI | simulated |\n|---|---|---|\n";
  md << fmt::format("| points per scan (mean) | {:.0f} | {:.0f} |\n", ks.points_mean, ss.points_mean);
  md << fmt::format("| rings visible | {} | {} |\n", ks.rings, ss.rings);
  md << fmt::format("| no-return fraction in the crop | {:.3f} | {:.3f} |\n", ks.no_return_fraction, ss.no_return_fraction);
  md << fmt::format("| median range (m) | {:.1f} | {:.1f} |\n", ks.range_median, ss.range_median);
  md << fmt::format("| columns per revolution | {} (estimated from the azimuth step) | {} |\n\n", kitti_columns, sensor.columns);
  md << "No-returns per ring: 1 - points / expected, expected = the columns whose ray direction lies in the crop "
        "(KITTI: for the ring's median elevation and the estimated columns per revolution; clipped at 0).\n"
        "Ground x: median x of the ring's points with |y| < 1.5 m and z < -1.2 m (straight ahead); spacing = "
        "difference to the next ring.\n\n";
  md << "| ring | KITTI points | sim points | KITTI no-ret | sim no-ret | KITTI elev (deg) | sim elev (deg) | KITTI ground x (m) | sim ground x (m) | KITTI spacing (m) | sim spacing (m) |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t r = 0; r < rings; ++r)
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r, cell(at(ks.points_per_ring, r), 0),
                      cell(at(ss.points_per_ring, r), 0), cell(at(ks.no_return_per_ring, r), 3), cell(at(ss.no_return_per_ring, r), 3),
                      cell(at(ks.elevation_deg, r)), cell(at(ss.elevation_deg, r)), cell(at(ks.ground_x, r)), cell(at(ss.ground_x, r)),
                      cell(at(ks.spacing, r)), cell(at(ss.spacing, r)));
  md << "\n| range bin (m) | KITTI fraction | sim fraction |\n|---|---|---|\n";
  for (int b = 0; b < kRangeBins; ++b)
    md << fmt::format("| {}-{} | {:.3f} | {:.3f} |\n", 5 * b, 5 * (b + 1), ks.range_fraction[static_cast<std::size_t>(b)],
                      ss.range_fraction[static_cast<std::size_t>(b)]);
  if (!md) throw std::runtime_error(fmt::format("{}.md: cannot write", base.string()));
  fmt::print("scanstats: KITTI {} scans, {:.0f} points, {} rings, no-return {:.3f}, median range {:.1f} m | sim {} scans, "
             "{:.0f} points, {} rings, no-return {:.3f}, median range {:.1f} m -> {}.{{json,md}}\n",
             ks.scans, ks.points_mean, ks.rings, ks.no_return_fraction, ks.range_median, ss.scans, ss.points_mean, ss.rings,
             ss.no_return_fraction, ss.range_median, base.string());
}

}  // namespace

void add_scanstats_command(CLI::App& app) {
  auto args = std::make_shared<ScanstatsArgs>();
  CLI::App* cmd = app.add_subcommand("scanstats", "Compare simulated scans with real KITTI scans (points/no-returns per ring, ranges, ground rings)");
  cmd->add_option("--kitti", args->kitti, "Folder of KITTI .bin scans")->capture_default_str();
  cmd->add_option("--sensor", args->sensor, "Simulated sensor")->capture_default_str();
  cmd->add_option("--seeds", args->seeds, "Number of simulated streets")->capture_default_str();
  cmd->add_option("--first-seed", args->first_seed, "First street seed")->capture_default_str();
  cmd->add_option("--results", args->results, "Output folder for sim_vs_kitti.{json,md,_rings.csv,_range.csv}")->capture_default_str();
  add_point_read_flags(cmd, args->read);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
