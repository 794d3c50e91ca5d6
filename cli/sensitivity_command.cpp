// `pcdist sensitivity`: one perturbation swept over evenly spaced levels on a patch, every metric's
// response curve (mean, std, normalised), sensitivity indices, JSON (+ CSV for plots/sensitivity.gp).

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "metric_flags.hpp"
#include "parameter_flags.hpp"
#include "pcdist/perturb/perturbation.hpp"
#include "pcdist/perturb/random.hpp"
#include "pcdist/sensitivity/input.hpp"
#include "pcdist/provenance.hpp"
#include "pcdist/sensitivity/sweep.hpp"
#include "point_read_flags.hpp"
#include "shard_flag.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct SensitivityArgs {
  std::string perturbation;
  std::string input;
  bool simulate = false;
  long points = 2048;
  int levels = 21;
  std::optional<double> max_level;
  int repeats = 3;
  std::string metrics = "all";
  std::string out, csv;
  std::uint64_t seed = 0;
  std::optional<std::string> sinkhorn;  // the sweep's Sinkhorn value: debiased S_eps (default) or biased <P_eps, C>
  MetricFlags metric_flags;  // --projections, --p, --epsilon, --emd-gap, ... over the sweep's overrides
  std::string input_format = "auto";
  PointReadFlags read;  // --fields, --ring-field, --range-image
  std::string shard;  // "I/N" (--shard)
};

// Seed streams derived from --seed (the sweep's repeats use mix_seed(seed, 0 .. 2R-1)).
constexpr std::uint64_t kPatchStream = 1'000'001;

/// --sinkhorn, or the metric's own --debiased true|false (its spelling in `pcdist distance`), default debiased.
/// @throws UsageError when both are given and disagree
std::string sinkhorn_variant(const SensitivityArgs& a) {
  const auto given = a.metric_flags.given_for(metrics::find_metric("sinkhorn"));
  std::optional<std::string> from_flag;
  if (const auto it = given.find("debiased"); it != given.end())
    from_flag = std::get<bool>(it->second) ? "debiased" : "biased";
  if (a.sinkhorn && from_flag && *a.sinkhorn != *from_flag) {
    throw UsageError(fmt::format("--sinkhorn {} contradicts --debiased {}", *a.sinkhorn, *from_flag == "debiased"));
  }
  return a.sinkhorn.value_or(from_flag.value_or("debiased"));
}

/// The sensitivity library's parameters (SweepOptions fields, cut_patch's points) -> this command's flags.
const ParameterFlags kSweepFlags = {{"levels", "levels"},   {"repeats", "repeats"},           {"max_level", "max"},
                                    {"metrics", "metrics"}, {"perturbation", "perturbation"}, {"points", "points"},
                                    {"variant", "sinkhorn"}};

sensitivity::SweepOptions sweep_options(const SensitivityArgs& a) {
  sensitivity::SweepOptions o;
  o.perturbation = a.perturbation;
  o.levels = a.levels;
  o.max_level = a.max_level;
  o.repeats = a.repeats;
  o.metrics = metrics::expand_metric_list(a.metrics);
  o.seed = a.seed;
  for (const auto& spec : metrics::metric_specs()) {
    auto& overrides = o.metric_options[spec.name];
    const auto given = a.metric_flags.given_for(spec);
    for (const auto& [option, value] : given) {
      // a flag replaces the sweep's own value of its alternative too (sinkhorn's --epsilon over a sweep's
      // blur); both given as flags is the user's conflict, refused below
      for (const auto& other : spec.options) {
        const bool alternative = other.excludes == option || spec.option(option)->excludes == other.name;
        if (alternative && other.name != option && given.count(other.name) == 0) overrides.erase(other.name);
      }
      overrides[option] = value;
    }
    try {
      spec.refuse_alternatives(given);  // sinkhorn's --epsilon (> 0) with --blur
      (void)spec.resolve(o.metric_options[spec.name]);
    } catch (const std::invalid_argument&) {
      (void)a.metric_flags.options_for(spec);  // rethrows as a UsageError naming the flag
      throw;
    }
  }
  sensitivity::set_sinkhorn_variant(o, sinkhorn_variant(a));  // its message maps to --sinkhorn (kSweepFlags)
  if (!a.shard.empty()) {
    const evaluate::Shard shard = parse_shard_flag(a.shard);
    o.shard_index = shard.index - 1;
    o.shard_count = shard.count;
  }
  return o;
}

/// The command line that computes the sweep (without --shard, --out and --csv: the unsharded run's numbers, which
/// `pcdist merge` of its shards reproduces) with the sweep's own options spelled out and the metric options that were given; the
/// resolved value of every metric option is in the JSON's params.metric_settings, so it says how to rerun it.
std::string command_line(const SensitivityArgs& a, const sensitivity::SweepOptions& o) {
  std::string s = fmt::format("pcdist sensitivity --perturbation {} {}", a.perturbation,
                              a.simulate ? std::string("--simulate") : fmt::format("--input '{}'", a.input));
  if (!a.simulate && a.input_format != "auto") s += " --input-format " + a.input_format;
  if (!a.simulate && a.read.fields != 4) s += fmt::format(" --fields {}", a.read.fields);
  if (!a.simulate && a.read.ring_field != -1) s += fmt::format(" --ring-field {}", a.read.ring_field);
  if (!a.simulate && !a.read.range_image.empty()) s += fmt::format(" --range-image '{}'", a.read.range_image);
  s += fmt::format(" --points {} --levels {} --max {} --repeats {} --metrics {} --seed {} --sinkhorn {}{}", a.points,
                   a.levels, sensitivity::effective_max_level(o), a.repeats, fmt::join(o.metrics, ","), a.seed,
                   sinkhorn_variant(a), a.metric_flags.given_text());
  return s;  // without --out/--csv: where the results go is not part of them (the shards of one sweep write to different files)
}

std::ofstream open_output(const std::string& path, const char* option) {
  std::ofstream out(path);
  if (!out) throw UsageError(fmt::format("{} {}: cannot open for writing", option, path));
  return out;
}

void run(const SensitivityArgs& a) {
  // required options checked here, not by CLI11, whose parse errors take two lines on stderr
  if (a.perturbation.empty()) {
    std::vector<std::string> names;
    for (const auto& info : perturb::perturbations()) names.push_back(info.name);
    throw UsageError(fmt::format("--perturbation NAME is required ({})", fmt::join(names, ", ")));
  }
  if (a.simulate == !a.input.empty()) {
    throw UsageError(a.simulate ? "--simulate replaces --input; give one or the other"
                                : "needs an input: --input FILE or --simulate");
  }
  if (a.out.empty()) throw UsageError("--out FILE.json is required");
  if (!a.shard.empty() && !a.csv.empty())
    throw UsageError("--csv with --shard: a shard has no curves yet; `pcdist merge SHARDS... --format csv` writes the CSV");
  const lidar::ReadOptions read_flags = read_options(a.read, "sensitivity");  // bad flags fail before any work
  const sensitivity::SweepOptions options = sweep_options(a);
  sensitivity::validate_sweep_options(options);  // before any work: bad options fail fast

  sensitivity::SweepInput input;
  if (a.simulate) {
    input = sensitivity::simulated_input(a.seed);
  } else {
    lidar::ReadOptions read = read_flags;
    if (a.input_format != "auto") read.format = lidar::parse_file_format(a.input_format);
    input = sensitivity::file_input(a.input, read);
  }
  const sensitivity::Patch patch = sensitivity::cut_patch(input, a.points, perturb::mix_seed(a.seed, kPatchStream));

  std::ofstream json_out = open_output(a.out, "--out");  // opened before the sweep: fail before the work
  std::ofstream csv_out;
  if (!a.csv.empty()) csv_out = open_output(a.csv, "--csv");

  const bool terminal = ::isatty(::fileno(stderr)) != 0;
  sensitivity::ProgressCallback progress;
  if (terminal) {
    progress = [&](const sensitivity::SweepProgress& p) {
      fmt::print(stderr, "\rpcdist sensitivity: {} {}/{} jobs ({:.0f}%), {:.1f} s", a.perturbation, p.done, p.total,
                 100.0 * p.done / p.total, p.elapsed_seconds);
      std::fflush(stderr);
    };
  }
  const sensitivity::SweepResult result = sensitivity::run_sweep(patch.points, patch.rings, options, progress);
  if (terminal) fmt::print(stderr, "\n");

  const std::string command = command_line(a, options);
  sensitivity::SweepContext context;
  context.input = input.name;
  context.command = command;
  const auto& centre = input.points.row(patch.centre_row);
  context.patch = {{"method", "nearest points to a seeded centre point"},
                   {"source_points", input.points.rows()},
                   {"centre_row", patch.centre_row},
                   {"centre", {centre(0), centre(1), centre(2)}},
                   {"radius", patch.radius},
                   {"rings", input.rings_source}};
  auto sweep = sensitivity::sweep_json(result, patch.points.rows(), context);
  if (options.shard_count > 1 || !a.shard.empty()) {
    sweep["kind"] = kSensitivityShardKind;
    sweep["shard"] = evaluate::Shard{options.shard_index + 1, options.shard_count}.to_json();
  }
  sweep["provenance"] = provenance(a.seed);
  json_out << sweep.dump(2) << '\n';
  if (!json_out) throw std::runtime_error(fmt::format("--out {}: write failed", a.out));
  if (csv_out.is_open()) {
    sensitivity::write_sweep_csv(sweep, csv_out);
    if (!csv_out) throw std::runtime_error(fmt::format("--csv {}: write failed", a.csv));
  }

  std::vector<std::string> timing;
  for (const auto& c : result.curves) timing.push_back(fmt::format("{} {:.1f}", c.metric, c.seconds));
  fmt::print(stderr, "pcdist sensitivity: {} on {} points, {} levels to {} x {} repeats, {} metrics in {:.1f} s "
             "(metric seconds: {}); wrote {}{}\n",
             result.perturbation, patch.points.rows(), result.levels.size(), result.levels.back(), result.repeats,
             result.curves.size(), result.seconds, fmt::join(timing, ", "), a.out, a.csv.empty() ? "" : ", " + a.csv);
}

}  // namespace

void add_sensitivity_command(CLI::App& app) {
  auto args = std::make_shared<SensitivityArgs>();
  std::vector<std::string> names;
  for (const auto& info : perturb::perturbations()) names.push_back(info.name);
  CLI::App* cmd = app.add_subcommand("sensitivity", "Sensitivity curves: each metric against a growing perturbation of a patch");
  cmd->add_option("--perturbation", args->perturbation, fmt::format("Required: one of {}", fmt::join(names, ", ")));
  cmd->add_option("--input", args->input, "Point file to cut the patch from (.xyz .txt .bin .ply .pcd .npy)");
  cmd->add_flag("--simulate", args->simulate, "Use the built-in synthetic 64-beam scan instead of --input");
  cmd->add_option("--points", args->points, "Patch size N (nearest points to a seeded centre)")->capture_default_str();
  cmd->add_option("--levels", args->levels, "Number of levels K, evenly spaced from 0 to --max")->capture_default_str();
  cmd->add_option("--max", args->max_level, "Largest level V (degrees for rotation); default per perturbation");
  cmd->add_option("--repeats", args->repeats, "Repeats R per level, with different seeds")->capture_default_str();
  cmd->add_option("--metrics", args->metrics, fmt::format("Comma-separated {}, or all", fmt::join(metrics::metric_names(), ",")))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "JSON output file (required)");
  cmd->add_option("--csv", args->csv, "CSV output file, one row per level (for plots/sensitivity.gp)");
  cmd->add_option("--seed", args->seed, "Seed for the scan, the patch, the perturbations and projections")->capture_default_str();
  cmd->add_option("--sinkhorn", args->sinkhorn,
                  "Sinkhorn's value: debiased (S_eps = OT_eps(X',X) - (OT_eps(X',X') + OT_eps(X,X))/2, 0 at X' = X) "
                  "or biased (<P_eps, C>, > 0 at X' = X); default debiased (--debiased true|false says the same)");
  // every metric option from the specs (sinkhorn's relative epsilon defaults to 1e-2 here, for speed);
  // --seed is the sweep's own (the swd/sgw seeds derive from it per repeat); the metric's --debiased is
  // accepted too, as another spelling of --sinkhorn
  args->metric_flags.add_to(cmd, {"seed"});
  cmd->add_option("--input-format", args->input_format, "Input format: auto, bin, ply, pcd, xyz, npy")->capture_default_str();
  add_point_read_flags(cmd, args->read);
  cmd->add_option("--shard", args->shard,
                  "I/N: run only the I-th of N parts of the (level, repeat) jobs (job k R + r where (k R + r) mod N = I - 1) "
                  "and write a shard JSON for `pcdist merge`");
  cmd->callback([args] {
    try {
      run(*args);
    } catch (const std::invalid_argument& e) {
      throw with_flag(e, kSweepFlags);  // the library names SweepOptions fields; the user reads the flags
    }
  });
}

}  // namespace pcdist::cli
