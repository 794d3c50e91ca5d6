// `pcdist calibrate SCAN... --out FILE`: every metric on known corruptions of each ground-truth scan (the metric
// calibration table; evaluate/include/pcdist/evaluate/calibration.hpp), on whole scans and with the patch protocol.

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/evaluate/calibration.hpp"
#include "pcdist/evaluate/dataset_summary.hpp"
#include "pcdist/evaluate/patch_regions.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/provenance.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

using nlohmann::json;

struct CalibrateArgs {
  std::vector<std::string> scans;
  std::string keep = "even", rings = "auto", out;
  int patches = 2;
  long patch_points = 8192, ot_points = 2048;
  long emd_points = static_cast<long>(evaluate::EvaluationOptions{}.emd_points);
  std::uint64_t seed = 0;
  PointReadFlags read;  // --fields, --ring-field, --range-image
};

void run(const CalibrateArgs& a) {
  if (a.scans.empty()) throw UsageError("needs at least one ground-truth SCAN");
  if (a.out.empty()) throw UsageError("--out FILE.json is required");
  if (a.keep != "even" && a.keep != "odd") throw UsageError(fmt::format("--keep must be even or odd, got '{}'", a.keep));
  if (a.patches < 0) throw UsageError(fmt::format("--patches must be >= 0, got {}", a.patches));
  if (a.patch_points < 1) throw UsageError(fmt::format("--patch-points must be >= 1, got {}", a.patch_points));
  if (a.emd_points < 0) throw UsageError(fmt::format("--emd-points must be >= 0 (0: full size), got {}", a.emd_points));
  if (a.ot_points < 1) throw UsageError(fmt::format("--ot-points must be >= 1, got {}", a.ot_points));
  const auto source = lidar::parse_ring_source(a.rings);
  const auto keep = lidar::parse_keep_rings(a.keep);
  const lidar::ReadOptions read = read_options(a.read, "calibrate");
  evaluate::CalibrationOptions o;
  o.evaluation.emd_points = a.emd_points;
  o.evaluation.seed = a.seed;
  o.ot_points = a.ot_points;
  const double margin = *std::max_element(o.evaluation.taus.begin(), o.evaluation.taus.end());
  const bool tty = ::isatty(fileno(stderr)) != 0;
  json whole = json::object(), patched = json::object(), cases = json::array(), names = json::array();
  for (const auto& path : a.scans) {
    const auto file = lidar::read_point_file(path, read);
    std::vector<int> ring;
    try {
      ring = lidar::assign_rings(file, source).ring;
    } catch (const std::runtime_error& e) {  // e.g. --rings column on a scan without one
      throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
    }
    const auto split = evaluate::split_by_parity(ring, keep);
    const std::string name = std::filesystem::path(path).filename().string();
    names.push_back(name);
    const auto corrupted = evaluate::calibration_cases(file.points, ring, keep, a.seed);
    for (std::size_t c = 0; c < corrupted.size(); ++c) {
      const auto& k = corrupted[c];
      if (names.size() == 1) cases.push_back({{"name", k.name}, {"description", k.description}});
      const std::string line = fmt::format("calibrate: {} [{}/{}] {}", name, c + 1, corrupted.size(), k.name);
      if (tty) fmt::print(stderr, "\r\033[K{}", line);
      else fmt::print(stderr, "{}\n", line);
      whole[k.name][name] = evaluate::calibrate_case(k.points, file.points, ring, split, o);
      if (a.patches == 0) continue;
      const auto regions = evaluate::patch_regions(k.points, file.points, split, a.patches, a.patch_points, margin, a.seed);
      std::vector<json> per_patch;
      for (const auto& r : regions)
        per_patch.push_back(evaluate::calibrate_case(k.points, file.points, ring, split, o, {&r.prediction_scored, &r.truth_scored}));
      patched[k.name][name] = evaluate::summarize_scans(per_patch, 1, a.seed).mean;
    }
  }
  if (tty) fmt::print(stderr, "\n");
  json out = {{"command", "pcdist calibrate"},
              {"scans", names},
              {"cases", cases},
              {"whole", whole},
              {"patches", patched},
              {"patch_protocol", {{"patches_per_scan", a.patches}, {"points", a.patch_points}, {"margin_m", margin}}},
              {"conventions", evaluate::conventions(o.evaluation, fmt::format("ring-id parity (--keep {})", a.keep),
                                                    "whole: nothing; patches: mean over the patches of a scan")},
              {"emd_points", a.emd_points},
              {"ot_points", a.ot_points},
              {"sinkhorn_max_iterations", o.sinkhorn_max_iterations}};
  std::ofstream f(a.out);
  if (!f) throw UsageError(fmt::format("--out {}: cannot open for writing", a.out));
  out["provenance"] = provenance(a.seed);
  f << out.dump(1) << "\n";
  if (!f) throw UsageError(fmt::format("--out {}: write failed", a.out));
  fmt::print(stderr, "calibrate: {} scans x {} cases -> {}\n", names.size(), cases.size(), a.out);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Every metric on known corruptions of ground-truth scans (the metric calibration table)");
  cmd->add_option("SCAN", a->scans, "Ground-truth scans (rings from a ring column, else firing order)");
  cmd->add_option("--out", a->out, "JSON output");
  cmd->add_option("--keep", a->keep, "Ring parity the 2x decimation keeps (even or odd)")->capture_default_str();
  cmd->add_option("--rings", a->rings, "Ring ids from: auto, column, order, elevation")->capture_default_str();
  cmd->add_option("--patches", a->patches, "Patches per scan for the patch protocol (0: whole scans only)")->capture_default_str();
  cmd->add_option("--patch-points", a->patch_points, "Ground-truth points per patch")->capture_default_str();
  cmd->add_option("--emd-points", a->emd_points, "EMD on equal-size subsamples of at most this many points (0: full size, n = the smaller side)")->capture_default_str();
  cmd->add_option("--ot-points", a->ot_points, "Sinkhorn divergence and SGW on subsamples of this many points")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the corruptions, subsamples, directions and patches")->capture_default_str();
  add_point_read_flags(cmd, a->read);
  cmd->callback([a] { run(*a); });
}

}  // namespace pcdist::cli
