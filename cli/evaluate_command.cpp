// `pcdist evaluate PRED GT [--low LOW]` and `pcdist evaluate --pred-dir P --gt-dir G [--low-dir L]`: an upsampled
// scan (or a data set of them) scored against the ground truth with the metrics of pcdist::evaluate
// (evaluate/include/pcdist/evaluate/scan_evaluation.hpp), whole scans or the patch protocol, with 95 % bootstrap
// intervals over scans.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pcdist/evaluate/dataset_summary.hpp"
#include "pcdist/evaluate/patch_regions.hpp"
#include "pcdist/evaluate/scan_evaluation.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/lidar/rings.hpp"
#include "evaluate_report.hpp"
#include "output_text.hpp"
#include "pcdist/provenance.hpp"
#include "result_journal.hpp"
#include "shard.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvaluateArgs {
  std::string prediction, truth, low;
  std::string prediction_dir, truth_dir, low_dir;
  std::string keep = "even";
  std::string rings = "auto";
  std::string tau = "0.05,0.1,0.2";
  double voxel = 0.1;
  int patches = 0;
  long patch_points = 8192;
  std::optional<double> margin;
  long emd_points = 8192;
  int projections = 100;
  std::uint64_t seed = 0;
  int bootstrap = 2000;
  std::string format = "table";
  std::string out;
  std::string label;
  std::string shard;  // "I/N" (--shard)
};

std::vector<double> parse_taus(const std::string& text) {
  std::vector<double> taus;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const double t = std::stod(item, &used);
      if (used != item.size() || !(t > 0.0) || !std::isfinite(t)) throw std::invalid_argument("bad");
      taus.push_back(t);
    } catch (const std::exception&) {
      throw UsageError(fmt::format("--tau: '{}' is not a distance > 0 in metres (expected e.g. 0.05,0.1,0.2)", item));
    }
  }
  if (taus.empty()) throw UsageError("--tau: empty list");
  return taus;
}

evaluate::EvaluationOptions evaluation_options(const EvaluateArgs& a) {
  if (!(a.voxel > 0.0) || !std::isfinite(a.voxel)) throw UsageError(fmt::format("--voxel must be > 0, got {}", a.voxel));
  if (a.patches < 0) throw UsageError(fmt::format("--patches must be >= 0, got {}", a.patches));
  if (a.patch_points < 1) throw UsageError(fmt::format("--patch-points must be >= 1, got {}", a.patch_points));
  if (a.margin && (!(*a.margin >= 0.0) || !std::isfinite(*a.margin)))
    throw UsageError(fmt::format("--margin must be >= 0, got {}", *a.margin));
  if (a.emd_points < 1) throw UsageError(fmt::format("--emd-points must be >= 1, got {}", a.emd_points));
  if (a.projections < 1) throw UsageError(fmt::format("--projections must be >= 1, got {}", a.projections));
  if (a.bootstrap < 1) throw UsageError(fmt::format("--bootstrap must be >= 1, got {}", a.bootstrap));
  if (a.format != "table" && a.format != "json") throw UsageError(fmt::format("--format must be table or json, got '{}'", a.format));
  if (a.keep != "even" && a.keep != "odd") throw UsageError(fmt::format("--keep must be even or odd, got '{}'", a.keep));
  evaluate::EvaluationOptions o;
  o.taus = parse_taus(a.tau);
  o.voxel_m = a.voxel;
  o.emd_points = a.emd_points;
  o.swd_projections = a.projections;
  o.seed = a.seed;
  return o;
}

struct ScanFiles {
  std::string name, prediction, truth, low;  // low may be empty
};

/// One scan pair: whole-scan scores, or the mean over its patches (with the patches listed).
json evaluate_files(const ScanFiles& f, const EvaluateArgs& a, const evaluate::EvaluationOptions& o) {
  const auto prediction = lidar::read_cloud(f.prediction);
  const auto truth_file = lidar::read_point_file(f.truth);
  const auto truth_ring = lidar::assign_rings(truth_file, lidar::parse_ring_source(a.rings)).ring;
  const auto split = f.low.empty()
                         ? evaluate::split_by_parity(truth_ring, lidar::parse_keep_rings(a.keep))
                         : evaluate::split_by_low(truth_file.points, truth_ring, lidar::read_cloud(f.low));
  json result;
  if (a.patches == 0) {
    result = evaluate::to_json(evaluate::evaluate_scan(prediction, truth_file.points, truth_ring, split, o));
  } else {
    const double margin = a.margin ? *a.margin : *std::max_element(o.taus.begin(), o.taus.end());
    const auto regions = evaluate::patch_regions(prediction, truth_file.points, split, a.patches, a.patch_points, margin, a.seed);
    std::vector<json> per_patch;
    for (const auto& r : regions) {
      auto j = evaluate::to_json(evaluate::evaluate_scan(prediction, truth_file.points, truth_ring, split, o,
                                                         {&r.prediction_scored, &r.truth_scored}));
      j["centre"] = {r.centre.x(), r.centre.y(), r.centre.z()};
      j["radius_m"] = r.radius_m;
      per_patch.push_back(std::move(j));
    }
    const auto summary = evaluate::summarize_scans(per_patch, a.bootstrap, a.seed);
    result = summary.mean;
    result["patches"] = per_patch;
    result["patches_ci95"] = summary.ci95;
  }
  result["name"] = f.name;
  result["files"] = {{"prediction", f.prediction}, {"truth", f.truth}, {"low", f.low.empty() ? json(nullptr) : json(f.low)}};
  result["points_in_files"] = {{"prediction", prediction.rows()}, {"truth", truth_file.points.rows()}};
  result["ring_split"] = split.method;
  return result;
}

bool is_point_file(const fs::path& p) {
  try {
    (void)lidar::format_from_path(p);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

/// stem -> path of the point files of a folder. @throws UsageError for a missing folder or two files of one stem.
std::map<std::string, std::string> point_files_by_stem(const std::string& dir, const char* option) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw UsageError(fmt::format("{} {}: not a folder", option, dir));
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || !is_point_file(e.path())) continue;
    const auto stem = e.path().stem().string();
    if (out.contains(stem))
      throw UsageError(fmt::format("{} {}: two point files named {} ({} and {})", option, dir, stem, out[stem], e.path().string()));
    out[stem] = e.path().string();
  }
  return out;
}

std::vector<ScanFiles> pair_files(const EvaluateArgs& a) {
  const auto predictions = point_files_by_stem(a.prediction_dir, "--pred-dir");
  const auto truths = point_files_by_stem(a.truth_dir, "--gt-dir");
  const auto lows = a.low_dir.empty() ? std::map<std::string, std::string>{} : point_files_by_stem(a.low_dir, "--low-dir");
  if (predictions.empty()) throw UsageError(fmt::format("--pred-dir {}: no point files", a.prediction_dir));
  std::vector<ScanFiles> pairs;
  for (const auto& [stem, path] : predictions) {
    const auto t = truths.find(stem);
    if (t == truths.end()) throw UsageError(fmt::format("--gt-dir {}: no ground truth named {} for {}", a.truth_dir, stem, path));
    ScanFiles f{stem, path, t->second, ""};
    if (!a.low_dir.empty()) {
      const auto l = lows.find(stem);
      if (l == lows.end()) throw UsageError(fmt::format("--low-dir {}: no low-resolution scan named {} for {}", a.low_dir, stem, path));
      f.low = l->second;
    }
    pairs.push_back(std::move(f));
  }
  if (truths.size() > pairs.size())
    fmt::print(stderr, "evaluate: {} of {} ground-truth files in {} have no prediction and are not scored\n",
               truths.size() - pairs.size(), truths.size(), a.truth_dir);
  return pairs;
}

/// Everything besides the data set's files and the shard that decides a scan's scores (the journal's header).
json scoring_settings(const EvaluateArgs& a) {
  return {{"keep", a.keep},       {"rings", a.rings},       {"tau", a.tau},
          {"voxel", a.voxel},     {"patches", a.patches},   {"patch_points", a.patch_points},
          {"margin", a.margin ? json(*a.margin) : json(nullptr)},
          {"emd_points", a.emd_points}, {"projections", a.projections}, {"seed", a.seed}};
}

void run(const EvaluateArgs& a, bool format_given) {
  const bool dataset = !a.prediction_dir.empty() || !a.truth_dir.empty();
  if (dataset) {
    if (a.prediction_dir.empty() || a.truth_dir.empty()) throw UsageError("a data set needs both --pred-dir and --gt-dir");
    if (!a.prediction.empty() || !a.low.empty()) throw UsageError("give either PRED GT [--low] or --pred-dir/--gt-dir, not both");
  } else {
    if (a.prediction.empty() || a.truth.empty()) throw UsageError("needs PRED GT (or --pred-dir P --gt-dir G)");
    if (!a.low_dir.empty()) throw UsageError("--low-dir needs --pred-dir/--gt-dir; for one pair use --low");
    if (!a.shard.empty()) throw UsageError("--shard needs a data set (--pred-dir/--gt-dir)");
  }
  const std::optional<Shard> shard = a.shard.empty() ? std::nullopt : std::optional(parse_shard(a.shard));
  if (shard && format_given && a.format != "json")
    throw UsageError(fmt::format("--shard writes the shard JSON that pcdist merge reads; --format {} does not apply", a.format));
  (void)lidar::parse_ring_source(a.rings);
  const auto options = evaluation_options(a);
  const auto all_files = dataset ? pair_files(a) : std::vector<ScanFiles>{{fs::path(a.prediction).stem().string(), a.prediction, a.truth, a.low}};
  std::vector<ScanFiles> files;
  for (std::size_t k = 0; k < all_files.size(); ++k)
    if (!shard || shard->owns(k)) files.push_back(all_files[k]);
  const std::string masking =
      a.patches == 0 ? std::string("nothing: whole scans")
                     : fmt::format("patch protocol: {} patches per scan of {} ground-truth points around seeded kept-ring "
                                   "centres; scored: points closer than R - {} m to the centre (R = patch radius), "
                                   "neighbours searched among all points",
                                   a.patches, a.patch_points,
                                   a.margin ? *a.margin : *std::max_element(options.taus.begin(), options.taus.end()));
  const std::string split_method =
      a.low.empty() && a.low_dir.empty()
          ? fmt::format("ring-id parity: the {} ring ids of the ground truth are kept (as pcdist decimate --keep {})", a.keep, a.keep)
          : "from the low-resolution input: a ground-truth ring is kept when at least half its points are in the input";
  const json conventions = evaluate::conventions(options, split_method, masking);
  const json header = dataset_header(a.label.empty() ? fs::path(a.prediction_dir).filename().string() : a.label,
                                     a.prediction_dir, a.truth_dir, a.low_dir, a.bootstrap, a.seed, conventions);

  // a data set written to --out is resumable: finished scans are journalled in OUT.partial
  std::optional<ResultJournal> journal;
  if (dataset && !a.out.empty()) {
    std::vector<std::string> names;
    for (const auto& f : files) names.push_back(f.name + " " + f.prediction + " " + f.truth + " " + f.low);
    journal.emplace(a.out, json{{"header", header},
                                {"settings", scoring_settings(a)},
                                {"shard", shard ? shard->to_json() : json(nullptr)},
                                {"scans", names}});
    if (!journal->finished().empty())
      fmt::print(stderr, "evaluate: resuming {}: {} of {} scans already scored\n", journal->path(), journal->finished().size(), files.size());
  }
  const bool tty = ::isatty(fileno(stderr)) != 0;
  std::vector<json> scans;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (journal && journal->finished().contains(files[k].name)) {
      scans.push_back(journal->finished().at(files[k].name));
      continue;
    }
    scans.push_back(evaluate_files(files[k], a, options));
    if (journal) journal->append(scans.back());
    if (dataset) {
      const auto& s = scans.back();
      const std::string line = fmt::format("evaluate: [{}/{}] {}: F@{} {}, dropped R@{} {}", k + 1, files.size(), files[k].name,
                                           options.taus.front(), table_number(s["fscore"][evaluate::tau_key(options.taus.front())]["f"]),
                                           options.taus.front(), table_number(s["dropped_rings"]["recall"][evaluate::tau_key(options.taus.front())]));
      if (tty) fmt::print(stderr, "\r\033[K{}", line);
      else fmt::print(stderr, "{}\n", line);
    }
  }
  if (dataset && tty) fmt::print(stderr, "\n");

  json out;
  if (shard) {
    out = {{"kind", kEvaluateShardKind},
           {"shard", shard->to_json()},
           {"data_set_scans", all_files.size()},
           {"header", header},
           {"settings", scoring_settings(a)},
           {"scans", scans}};
  } else if (dataset) {
    out = dataset_report(header, scans);
  } else {
    out = scans.front();
    if (!a.label.empty()) out["method"] = a.label;
    out["conventions"] = conventions;
  }
  out["provenance"] = provenance(a.seed);
  if (a.format == "json" || shard) {
    write_output(a.out, out.dump(2) + "\n");
  } else if (!dataset && a.patches > 0) {
    std::vector<json> patches = out["patches"].get<std::vector<json>>();
    for (std::size_t i = 0; i < patches.size(); ++i) patches[i]["name"] = fmt::format("patch {}", i);
    write_output(a.out, evaluation_table(patches, evaluate::DatasetSummary{out, out["patches_ci95"]}, options.taus));
  } else if (dataset) {
    write_output(a.out, dataset_table(out));
  } else {
    write_output(a.out, evaluation_table(scans, std::nullopt, options.taus));
  }
  if (journal) journal->remove();
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate", "Score upsampled scans against the ground truth: CD HD EMD SWD, F-score, dropped/kept-ring recall, "
                  "range MAE, voxel IoU, ring balance");
  cmd->add_option("PRED", a->prediction, "Upsampled scan (any point format)");
  cmd->add_option("GT", a->truth, "Ground-truth full-resolution scan (rings from its ring column, else firing order)");
  cmd->add_option("--low", a->low, "The low-resolution input (its rings are the kept ones); default: --keep parity");
  cmd->add_option("--pred-dir", a->prediction_dir, "Folder of upsampled scans (paired with --gt-dir by file name stem)");
  cmd->add_option("--gt-dir", a->truth_dir, "Folder of ground-truth scans");
  cmd->add_option("--low-dir", a->low_dir, "Folder of low-resolution inputs");
  cmd->add_option("--keep", a->keep, "Without --low: the kept ring-id parity (even or odd)")->capture_default_str();
  cmd->add_option("--rings", a->rings, "Ground-truth ring ids from: auto (ring column, else firing order), column, order, elevation")
      ->capture_default_str();
  cmd->add_option("--tau", a->tau, "F-score / recall thresholds in metres, comma-separated")->capture_default_str();
  cmd->add_option("--voxel", a->voxel, "Voxel edge in metres")->capture_default_str();
  cmd->add_option("--patches", a->patches, "0: whole scans; N: the patch protocol with N patches per scan")->capture_default_str();
  cmd->add_option("--patch-points", a->patch_points, "Ground-truth points per patch")->capture_default_str();
  cmd->add_option("--margin", a->margin, "Border band masked out of each patch, metres (default: the largest tau)");
  cmd->add_option("--emd-points", a->emd_points, "EMD on equal-size subsamples of at most this many points")->capture_default_str();
  cmd->add_option("--projections", a->projections, "SWD directions")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of subsamples, SWD directions, patch centres and the bootstrap")->capture_default_str();
  cmd->add_option("--bootstrap", a->bootstrap, "Bootstrap resamples of the 95 % interval")->capture_default_str();
  CLI::Option* format = cmd->add_option("--format", a->format, "table or json")->capture_default_str();
  cmd->add_option("--out", a->out, "Write the report here instead of stdout");
  cmd->add_option("--label", a->label, "Name of the method in the JSON (default: the --pred-dir folder name)");
  cmd->add_option("--shard", a->shard,
                  "I/N: score only the I-th of N parts of the data set (scans in file-name order, every N-th from the I-th) and "
                  "write the shard JSON for `pcdist merge`");
  cmd->callback([a, format] { run(*a, format->count() > 0); });
}

}  // namespace pcdist::cli
