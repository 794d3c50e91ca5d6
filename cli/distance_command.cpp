// `pcdist distance A B`: every requested metric between two point files, as a table or JSON.
// A metric that runs long (swd/sgw with many projections) prints progress lines on stderr.

#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "example_clouds.hpp"
#include "metric_flags.hpp"
#include "metric_runner.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "pcdist/provenance.hpp"
#include "progress_printer.hpp"
#include "subsample.hpp"
#include "point_read_flags.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct DistanceArgs {
  std::string a, b;
  bool example = false;
  std::string metric = "all";
  MetricFlags metric_flags;  // --projections, --p, --seed, --epsilon, --emd-gap, ... (metric_specs())
  std::string format = "table";
  std::optional<long> equalize;
  std::string input_format = "auto";
  PointReadFlags read;  // --fields, --ring-field, --range-image
};

struct Input {
  std::string path;
  Cloud cloud;
};

std::vector<std::string> parse_metric_list(const std::string& list) {
  const std::vector<std::string> names = metrics::expand_metric_list(list);
  for (const auto& name : names) {
    if (!metrics::is_metric(name)) {
      throw UsageError(
          fmt::format("--metric: unknown metric '{}' (known: {}, or all)", name, fmt::join(metrics::metric_names(), ", ")));
    }
  }
  if (names.empty()) throw UsageError("--metric: empty list");
  return names;
}

void validate(const DistanceArgs& args) {
  if (args.example != (args.a.empty() && args.b.empty())) {
    throw UsageError(args.example ? "--example replaces the files A and B; give one or the other"
                                  : "needs two point files A B (or --example)");
  }
  if (!args.example && args.b.empty()) throw UsageError("needs two point files A B, got one");
  for (const auto& spec : metrics::metric_specs()) (void)args.metric_flags.options_for(spec);  // UsageError naming the flag
  if (args.format != "table" && args.format != "json") {
    throw UsageError(fmt::format("--format must be table or json, got '{}'", args.format));
  }
  if (args.read.fields < 3) throw UsageError(fmt::format("--fields must be >= 3, got {}", args.read.fields));
}

std::pair<Input, Input> load_inputs(const DistanceArgs& args) {
  if (args.example) return {{"example:patch", example_patch()}, {"example:patch_jittered", example_patch_jittered()}};
  lidar::ReadOptions options = read_options(args.read, "distance");
  if (args.input_format != "auto") options.format = lidar::parse_file_format(args.input_format);
  return {{args.a, lidar::read_cloud(args.a, options)}, {args.b, lidar::read_cloud(args.b, options)}};
}

nlohmann::json to_json(const MetricReport& r) {
  if (r.skipped) return {{"value", nullptr}, {"status", "skipped"}, {"reason", r.reason}};
  return {{"value", r.value}, {"seconds", r.seconds}, {"status", r.status}, {"params", r.params}};
}

void print_table(const Input& a, const Input& b, const std::vector<MetricReport>& reports) {
  fmt::print("A: {} ({} points)\nB: {} ({} points)\n\n", a.path, a.cloud.rows(), b.path, b.cloud.rows());
  fmt::print("{:<10} {:>14} {:>15} {:>10}\n", "metric", "value", "status", "seconds");
  for (const auto& r : reports) {
    if (r.skipped) {
      fmt::print("{:<10} {:>14} {:>15} {:>10}  {}\n", r.name, "-", "skipped", "-", r.reason);
    } else {
      fmt::print("{:<10} {:>14.6e} {:>15} {:>10.4f}\n", r.name, r.value, r.status, r.seconds);
    }
  }
}

void run(const DistanceArgs& args) {
  validate(args);
  const std::vector<std::string> names = parse_metric_list(args.metric);
  auto [a, b] = load_inputs(args);
  if (args.equalize) {
    // --seed is also the directions' seed of swd and sgw (validated there: an integer >= 0)
    const auto seed = static_cast<std::uint64_t>(std::stoull(args.metric_flags.raw("seed").value_or("0")));
    a.cloud = subsample(a.cloud, *args.equalize, seed, "A");
    b.cloud = subsample(b.cloud, *args.equalize, seed + 1, "B");
  }
  const bool explicit_list = args.metric != "all";
  const bool same_size = a.cloud.rows() == b.cloud.rows();

  std::vector<MetricReport> reports;
  for (const auto& name : names) {
    const metrics::MetricSpec& spec = metrics::find_metric(name);
    if (spec.equal_sizes && !same_size) {
      const std::string reason = fmt::format(
          "{} needs clouds of equal size (a bijection); A has {} and B has {} points: add --equalize N to "
          "subsample both to N points",
          name, a.cloud.rows(), b.cloud.rows());
      if (explicit_list) throw UsageError(reason);
      reports.push_back({.name = name, .skipped = true, .reason = reason});
      continue;
    }
    metrics::MetricOptions options = args.metric_flags.options_for(spec);
    options.set_progress(stderr_progress(fmt::format("pcdist distance: {}", name)));  // long swd/sgw runs
    reports.push_back(run_metric(spec, a.cloud, b.cloud, options));
  }

  if (args.format == "json") {
    nlohmann::json out;
    out["a"] = {{"path", a.path}, {"points", a.cloud.rows()}};
    out["b"] = {{"path", b.path}, {"points", b.cloud.rows()}};
    out["metrics"] = nlohmann::json::object();
    for (const auto& r : reports) out["metrics"][r.name] = to_json(r);
    out["provenance"] = provenance(std::stoull(args.metric_flags.raw("seed").value_or("0")));
    std::cout << out.dump(2) << '\n';
  } else {
    print_table(a, b, reports);
  }
}

}  // namespace

void add_distance_command(CLI::App& app) {
  auto args = std::make_shared<DistanceArgs>();
  CLI::App* cmd = app.add_subcommand("distance", "Distances between two point clouds (A is the prediction, B the target)");
  cmd->add_option("A", args->a, "First point file (.xyz .txt .bin .ply .pcd .npy)");
  cmd->add_option("B", args->b, "Second point file");
  cmd->add_flag("--example", args->example, "Use the built-in example pair: a synthetic lidar patch and its jittered copy");
  cmd->add_option("--metric", args->metric, fmt::format("Comma-separated list of {}, or all", fmt::join(metrics::metric_names(), ",")))
      ->capture_default_str();
  args->metric_flags.add_to(cmd);  // every metric option, from the specs; --seed also seeds --equalize
  cmd->add_option("--format", args->format, "Output: table or json")->capture_default_str();
  cmd->add_option("--equalize", args->equalize, "Subsample both clouds to N points (deterministic from --seed)");
  cmd->add_option("--input-format", args->input_format, "Input format: auto (by extension), bin, ply, pcd, xyz, npy")
      ->capture_default_str();
  cmd->add_option("--fields", args->read.fields, "Floats per point in .bin files (KITTI 4, nuScenes 5)")->capture_default_str();
  add_point_read_flags(cmd, args->read, false);
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
