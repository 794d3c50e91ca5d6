// `pcdist evaluate PRED GT [--low LOW]` and `pcdist evaluate --pred-dir P --gt-dir G [--low-dir L]`: an upsampled
// scan (or a data set of them) scored against the ground truth by pcdist::evaluate (scan_evaluation.hpp,
// dataset_evaluation.hpp), whole scans or the patch protocol, with 95 % bootstrap intervals over scans.

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_text.hpp"
#include "pcdist/evaluate/dataset_evaluation.hpp"
#include "pcdist/evaluate/dataset_report.hpp"
#include "pcdist/evaluate/dataset_summary.hpp"
#include "pcdist/lidar/rings.hpp"
#include "pcdist/provenance.hpp"
#include "pcdist/lidar/range_projection.hpp"
#include "point_read_flags.hpp"
#include "shard_flag.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvaluateArgs {
  std::string prediction, truth, low;
  std::string prediction_dir, truth_dir, low_dir;
  std::string keep = "even";
  int factor = 2;
  PointReadFlags read;
  double range_max = 0.0;
  std::string rings = "auto";
  std::string tau = "0.05,0.1,0.2";
  double voxel = 0.1;
  int patches = 0;
  long patch_points = 8192;
  std::optional<double> margin;
  long emd_points = static_cast<long>(evaluate::EvaluationOptions{}.emd_points);
  int projections = 100;
  std::uint64_t seed = 0;
  int bootstrap = 2000;
  std::string format = "table";
  std::string out;
  std::string csv;  // the per-scan CSV (--csv)
  std::string label;
  int threads = 0;        // OpenMP threads of the metrics; 0: OpenMP's default
  bool progress = false;  // --progress: the per-scan line with the time and the ETA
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
  if (a.emd_points < 0) throw UsageError(fmt::format("--emd-points must be >= 0 (0: full size), got {}", a.emd_points));
  if (a.projections < 1) throw UsageError(fmt::format("--projections must be >= 1, got {}", a.projections));
  if (a.bootstrap < 1) throw UsageError(fmt::format("--bootstrap must be >= 1, got {}", a.bootstrap));
  if (a.format != "table" && a.format != "json") throw UsageError(fmt::format("--format must be table or json, got '{}'", a.format));
  if (a.keep != "even" && a.keep != "odd") throw UsageError(fmt::format("--keep must be even or odd, got '{}'", a.keep));
  if (a.factor != 2 && a.factor != 4 && a.factor != 8) throw UsageError(fmt::format("--factor must be 2, 4 or 8, got {}", a.factor));
  if (!(a.range_max >= 0.0) || !std::isfinite(a.range_max))
    throw UsageError(fmt::format("--range-max must be >= 0 metres (0: no max-range rule), got {}", a.range_max));
  evaluate::EvaluationOptions o;
  o.range_max_m = a.range_max;
  o.taus = parse_taus(a.tau);
  o.voxel_m = a.voxel;
  o.emd_points = a.emd_points;
  o.swd_projections = a.projections;
  o.seed = a.seed;
  return o;
}

/// The data-set options of the flags (checked by evaluation_options).
evaluate::DatasetOptions dataset_options(const EvaluateArgs& a) {
  evaluate::DatasetOptions o;
  o.scoring = evaluation_options(a);
  o.rings = a.rings;
  o.keep = a.keep;
  o.factor = a.factor;
  o.read = read_options(a.read, "evaluate");
  if (o.read.range_image) {  // score on the inputs' own grid: TULIP's 64 x 1024 with --range-image kitti
    o.scoring.range_image.height = o.read.range_image->height();
    o.scoring.range_image.width = o.read.range_image->width();
  }
  o.patches = a.patches;
  o.patch_points = a.patch_points;
  o.margin_m = a.margin;
  o.bootstrap = a.bootstrap;
  return o;
}

/// The folders' scans; a folder error names its flag.
std::vector<evaluate::ScanFiles> dataset_files(const EvaluateArgs& a) {
  std::error_code ec;
  for (const auto& [dir, option] : {std::pair{a.prediction_dir, "--pred-dir"}, {a.truth_dir, "--gt-dir"}, {a.low_dir, "--low-dir"}})
    if (!dir.empty() && !fs::is_directory(dir, ec)) throw UsageError(fmt::format("{} {}: not a folder", option, dir));
  const auto files = evaluate::pair_dataset_files(a.prediction_dir, a.truth_dir, a.low_dir);
  if (files.unpaired_truths > 0)
    fmt::print(stderr, "evaluate: {} of {} ground-truth files in {} have no prediction and are not scored\n", files.unpaired_truths,
               files.unpaired_truths + files.scans.size(), a.truth_dir);
  return files.scans;
}

/// "evaluate: [k/n] NAME: F@tau F, dropped R@tau R" for the first tau.
std::string progress_line(std::size_t done, std::size_t total, const std::string& name, const json& scan, double tau) {
  const std::string key = evaluate::tau_key(tau);
  return fmt::format("evaluate: [{}/{}] {}: F@{} {}, dropped R@{} {}", done, total, name, tau, evaluate::table_number(scan["fscore"][key]["f"]),
                     tau, evaluate::table_number(scan["dropped_rings"]["recall"][key]));
}

/// "mm:ss" of a duration in seconds (minutes past 59 are not wrapped).
std::string minutes_seconds(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  return fmt::format("{:02}:{:02}", s / 60, s % 60);
}

/// "evaluate: scan k/n NAME (T s), ETA mm:ss": T the seconds of this scan; the ETA is the mean seconds of the
/// scans scored so far in this run times the scans left.
std::string eta_line(std::size_t done, std::size_t total, const std::string& name, double scan_s, double mean_s) {
  return fmt::format("evaluate: scan {}/{} {} ({:.1f} s), ETA {}", done, total, name, scan_s,
                     minutes_seconds(mean_s * static_cast<double>(total - done)));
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
  if (a.threads < 0) throw UsageError(fmt::format("--threads must be >= 0 (0: all cores), got {}", a.threads));
  if (!a.shard.empty() && !a.csv.empty())
    throw UsageError("--csv with --shard: `pcdist merge SHARDS... --csv FILE` writes the data set's CSV");
  if (a.threads > 0) omp_set_num_threads(a.threads);
  const std::optional<evaluate::Shard> shard = a.shard.empty() ? std::nullopt : std::optional(parse_shard_flag(a.shard));
  if (shard && format_given && a.format != "json")
    throw UsageError(fmt::format("--shard writes the shard JSON that pcdist merge reads; --format {} does not apply", a.format));
  (void)lidar::parse_ring_source(a.rings);
  const evaluate::DatasetOptions options = dataset_options(a);
  const double first_tau = options.scoring.taus.front();
  const json conventions = evaluate::dataset_conventions(options, !a.low.empty() || !a.low_dir.empty());

  if (!dataset) {
    const evaluate::ScanFiles files{fs::path(a.prediction).stem().string(), a.prediction, a.truth, a.low};
    json out = evaluate::evaluate_scan_files(files, options);
    if (!a.csv.empty()) write_output(a.csv, evaluate::scans_csv(std::vector<json>(1, out)), "--csv");  // the scan's own keys
    if (!a.label.empty()) out["method"] = a.label;
    out["conventions"] = conventions;
    out["provenance"] = provenance(a.seed);
    if (a.format == "json") {
      write_output(a.out, out.dump(2) + "\n");
    } else if (a.patches > 0) {
      std::vector<json> patches = out["patches"].get<std::vector<json>>();
      for (std::size_t i = 0; i < patches.size(); ++i) patches[i]["name"] = fmt::format("patch {}", i);
      write_output(a.out, evaluate::evaluation_table(patches, evaluate::DatasetSummary{out, out["patches_ci95"]}, options.scoring.taus));
    } else {
      write_output(a.out, evaluate::evaluation_table(std::vector<json>(1, out), std::nullopt, options.scoring.taus));
    }
    return;
  }

  evaluate::DatasetRun dataset_run;
  dataset_run.scans = dataset_files(a);
  dataset_run.options = options;
  dataset_run.shard = shard;
  dataset_run.header = evaluate::dataset_header(a.label.empty() ? fs::path(a.prediction_dir).filename().string() : a.label, a.prediction_dir,
                                        a.truth_dir, a.low_dir, a.bootstrap, a.seed, conventions);

  // a data set written to --out is resumable: finished scans are journalled in OUT.partial
  std::optional<evaluate::ResultJournal> journal;
  if (!a.out.empty()) {
    journal.emplace(a.out, evaluate::journal_header(dataset_run));
    if (!journal->finished().empty())
      fmt::print(stderr, "evaluate: resuming {}: {} of {} scans already scored\n", journal->path(), journal->finished().size(),
                 evaluate::shard_scans(dataset_run).size());
  }
  // a terminal, or --progress: the line with the time and the ETA; else the line with the scores
  const bool tty = ::isatty(fileno(stderr)) != 0;
  using Clock = std::chrono::steady_clock;
  Clock::time_point last = Clock::now();
  double scored_s = 0.0;
  std::size_t scored = 0;
  const auto print_progress = [&](std::size_t done, std::size_t total, const evaluate::ScanFiles& f, const json& scan) {
    const Clock::time_point now = Clock::now();
    const double scan_s = std::chrono::duration<double>(now - last).count();
    last = now;
    scored_s += scan_s;
    ++scored;
    const std::string line = tty || a.progress ? eta_line(done, total, f.name, scan_s, scored_s / static_cast<double>(scored))
                                               : progress_line(done, total, f.name, scan, first_tau);
    if (tty) fmt::print(stderr, "\r\033[K{}", line);
    else fmt::print(stderr, "{}\n", line);
    std::fflush(stderr);
  };
  const std::vector<json> scans = evaluate::evaluate_dataset_scans(dataset_run, journal ? &*journal : nullptr, print_progress);
  if (tty) fmt::print(stderr, "\n");

  json out = shard ? evaluate::shard_result(dataset_run, scans) : evaluate::dataset_report(dataset_run.header, scans);
  out["provenance"] = provenance(a.seed);
  if (!a.csv.empty()) write_output(a.csv, evaluate::scans_csv(scans), "--csv");
  write_output(a.out, a.format == "json" || shard ? out.dump(2) + "\n" : evaluate::dataset_table(out));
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
  cmd->add_option("--factor", a->factor, "Without --low: one ring in FACTOR was kept (2, 4, 8; ring id mod FACTOR = 0 even, 1 odd)")
      ->capture_default_str();
  cmd->add_option("--range-max", a->range_max,
                  "range_mae_all_pixels: ranges beyond this many metres count as empty pixels (TULIP's rule); 0: no rule")
      ->capture_default_str();
  add_point_read_flags(cmd, a->read);
  cmd->add_option("--rings", a->rings, "Ground-truth ring ids from: auto (ring column, else firing order), column, order, elevation")
      ->capture_default_str();
  cmd->add_option("--tau", a->tau, "F-score / recall thresholds in metres, comma-separated")->capture_default_str();
  cmd->add_option("--voxel", a->voxel, "Voxel edge in metres")->capture_default_str();
  cmd->add_option("--patches", a->patches, "0: whole scans; N: the patch protocol with N patches per scan")->capture_default_str();
  cmd->add_option("--patch-points", a->patch_points, "Ground-truth points per patch")->capture_default_str();
  cmd->add_option("--margin", a->margin, "Border band masked out of each patch, metres (default: the largest tau)");
  cmd->add_option("--emd-points", a->emd_points, "EMD on equal-size subsamples of at most this many points (0: full size, n = the smaller side)")
      ->capture_default_str();
  cmd->add_option("--projections", a->projections, "SWD directions")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of subsamples, SWD directions, patch centres and the bootstrap")->capture_default_str();
  cmd->add_option("--bootstrap", a->bootstrap, "Bootstrap resamples of the 95 % interval")->capture_default_str();
  CLI::Option* format = cmd->add_option("--format", a->format, "table or json")->capture_default_str();
  cmd->add_option("--out", a->out, "Write the report here instead of stdout");
  cmd->add_option("--csv", a->csv,
                  "Also write the per-scan CSV here: a row per scan, its name and each per-scan number of the JSON, in "
                  "its order (a sharded run: pcdist merge --csv)");
  cmd->add_option("--threads", a->threads, "OpenMP threads of the metrics (0: all cores, or OMP_NUM_THREADS)")->capture_default_str();
  cmd->add_flag("--progress", a->progress,
                "After each scan print \"evaluate: scan i/N NAME (T s), ETA mm:ss\" on stderr (the default on a terminal)");
  cmd->add_option("--label", a->label, "Name of the method in the JSON (default: the --pred-dir folder name)");
  cmd->add_option("--shard", a->shard,
                  "I/N: score only the I-th of N parts of the data set (scans in file-name order, every N-th from the I-th) and "
                  "write the shard JSON for `pcdist merge`");
  cmd->callback([a, format] { run(*a, format->count() > 0); });
}

}  // namespace pcdist::cli
