// `pcdist distance A B`: every requested metric between two point files, as a table or JSON.

#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "example_clouds.hpp"
#include "metric_runner.hpp"
#include "pcdist/lidar/point_file.hpp"
#include "subsample.hpp"
#include "usage_error.hpp"

namespace pcdist::cli {
namespace {

struct DistanceArgs {
  std::string a, b;
  bool example = false;
  std::string metric = "all";
  std::optional<double> epsilon;
  int projections = 100;
  int p = 1;
  std::uint64_t seed = 0;
  std::string format = "table";
  std::optional<long> equalize;
  std::string input_format = "auto";
  int fields = 4;
};

struct Input {
  std::string path;
  Cloud cloud;
};

std::vector<std::string> parse_metric_list(const std::string& list) {
  const std::vector<std::string> names = metrics::expand_metric_list(list);
  const auto& known = metrics::known_metric_names();
  for (const auto& name : names) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw UsageError(fmt::format("--metric: unknown metric '{}' (known: {}, or all)", name, fmt::join(known, ", ")));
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
  if (args.epsilon && !(*args.epsilon > 0.0 && std::isfinite(*args.epsilon))) {
    throw UsageError(fmt::format("--epsilon must be a finite number > 0, got {}", *args.epsilon));
  }
  if (args.projections <= 0) throw UsageError(fmt::format("--projections must be > 0, got {}", args.projections));
  if (args.p != 1 && args.p != 2) throw UsageError(fmt::format("--p must be 1 or 2, got {}", args.p));
  if (args.format != "table" && args.format != "json") {
    throw UsageError(fmt::format("--format must be table or json, got '{}'", args.format));
  }
  if (args.fields < 3) throw UsageError(fmt::format("--fields must be >= 3, got {}", args.fields));
}

std::pair<Input, Input> load_inputs(const DistanceArgs& args) {
  if (args.example) return {{"example:patch", example_patch()}, {"example:patch_jittered", example_patch_jittered()}};
  lidar::ReadOptions options;
  options.bin_fields = args.fields;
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
    a.cloud = subsample(a.cloud, *args.equalize, args.seed, "A");
    b.cloud = subsample(b.cloud, *args.equalize, args.seed + 1, "B");
  }
  const bool explicit_list = args.metric != "all";
  const bool same_size = a.cloud.rows() == b.cloud.rows();
  const metrics::MetricSettings settings{
      .projections = args.projections, .p = args.p, .seed = args.seed, .sinkhorn_epsilon = args.epsilon};

  std::vector<MetricReport> reports;
  for (const auto& name : names) {
    if (metrics::needs_equal_sizes(name) && !same_size) {
      const std::string reason = fmt::format(
          "{} needs clouds of equal size (a bijection); A has {} and B has {} points: add --equalize N to "
          "subsample both to N points",
          name, a.cloud.rows(), b.cloud.rows());
      if (explicit_list) throw UsageError(reason);
      reports.push_back({.name = name, .skipped = true, .reason = reason});
      continue;
    }
    reports.push_back(run_metric(name, a.cloud, b.cloud, settings));
  }

  if (args.format == "json") {
    nlohmann::json out;
    out["a"] = {{"path", a.path}, {"points", a.cloud.rows()}};
    out["b"] = {{"path", b.path}, {"points", b.cloud.rows()}};
    out["metrics"] = nlohmann::json::object();
    for (const auto& r : reports) out["metrics"][r.name] = to_json(r);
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
  cmd->add_option("--metric", args->metric, "Comma-separated list of cd,hd,emd,emd_exact,sinkhorn,swd,sgw, or all")
      ->capture_default_str();
  cmd->add_option("--epsilon", args->epsilon, "Absolute Sinkhorn regulariser (squared-distance units); default: 1e-3 x bbox diagonal^2");
  cmd->add_option("--projections", args->projections, "Projections L for swd and sgw")->capture_default_str();
  cmd->add_option("--p", args->p, "SWD exponent: 1 (the paper's loss) or 2")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed for projections and --equalize")->capture_default_str();
  cmd->add_option("--format", args->format, "Output: table or json")->capture_default_str();
  cmd->add_option("--equalize", args->equalize, "Subsample both clouds to N points (deterministic from --seed)");
  cmd->add_option("--input-format", args->input_format, "Input format: auto (by extension), bin, ply, pcd, xyz, npy")
      ->capture_default_str();
  cmd->add_option("--fields", args->fields, "Floats per point in .bin files (KITTI 4, nuScenes 5)")->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace pcdist::cli
