#pragma once
/// @file sweep.hpp
/// The sensitivity-curve runner: a perturbation swept over evenly spaced levels, each level repeated
/// with different seeds, every requested metric between the clean patch X and the perturbed patch X'.
/// This regenerates the paper's "distance metrics on jitter / rotation (normalized)" figures.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pcdist/cloud.hpp"
#include "pcdist/metrics/metric_spec.hpp"
#include "pcdist/sensitivity/indices.hpp"

namespace pcdist::sensitivity {

/// Options given per metric (metric name -> option name -> value), over the metric's own defaults.
using MetricOverrides = std::map<std::string, std::map<std::string, metrics::OptionValue>>;

/// The overrides of sweeps (recorded in the JSON "params"): pcdist::metrics' defaults (Sinkhorn at its
/// default blur, 0.1 m) except Sinkhorn's debiased divergence S_eps(X', X) = OT_eps(X', X) - (OT_eps(X', X') +
/// OT_eps(X, X)) / 2 (sinkhorn_variants(): "debiased") instead of the biased <P_eps, C>, which is
/// far from 0 at X' = X, so its normalised curve starts high and says nothing about sensitivity.
/// The swd/sgw "seed" is set per repeat (metric_seed), whatever is given.
MetricOverrides sweep_metric_overrides();

/// The resolved options of every metric of a sweep as JSON ({"swd": {"projections": 100, ...}, ...});
/// a metric's "seed" reads "metric_seed(seed, repeat)".
nlohmann::json metric_options_json(const std::map<std::string, metrics::MetricOptions>& options);

struct SweepOptions {
  std::string perturbation = "jitter";  ///< a pcdist::perturb::perturbations() name
  int levels = 21;                      ///< K >= 2
  std::optional<double> max_level;      ///< V > 0; unset: the perturbation's default_max
  int repeats = 3;                      ///< R >= 1
  std::vector<std::string> metrics = metrics::default_metric_names();
  std::uint64_t seed = 0;
  MetricOverrides metric_options = sweep_metric_overrides();
  /// A shard of the sweep: only the jobs (level k, repeat r) with (k R + r) mod shard_count == shard_index
  /// run; the others' values stay NaN and, when shard_count > 1, the curves' statistics are left empty
  /// (merge_sweep_shards completes them from all the shards).
  int shard_index = 0;
  int shard_count = 1;
};

/// Checks the options alone (no input needed): known perturbation and metrics, K >= 2, R >= 1, V in
/// the perturbation's range, metric settings. @throws std::invalid_argument naming the function and
/// the SweepOptions field ("pcdist::sensitivity::validate_sweep_options: levels must be >= 2, got 1").
void validate_sweep_options(const SweepOptions& options);

/// The largest level the options ask for: max_level or the perturbation's default_max.
double effective_max_level(const SweepOptions& options);

/// K levels l_k = V k / (K - 1), k = 0..K-1 (l_0 = 0, l_{K-1} = V exactly).
/// @throws std::invalid_argument if count < 2 or V is not finite and > 0
std::vector<double> sweep_levels(int count, double max_level);

/// Seeds of repeat r (common random numbers: the same at every level, so a curve is smooth in the
/// level): perturbation perturb::mix_seed(seed, 2 r), swd/sgw projections perturb::mix_seed(seed, 2 r + 1).
std::uint64_t perturbation_seed(std::uint64_t seed, int repeat);
std::uint64_t metric_seed(std::uint64_t seed, int repeat);

struct MetricCurve {
  std::string metric;
  std::vector<std::vector<double>> values;  ///< [level][repeat]
  std::vector<double> mean, stddev, normalized;  ///< per level; stddev with denominator R - 1 (0 if R = 1)
  SensitivityIndices indices;
  double seconds = 0.0;  ///< compute time of this metric over the sweep, all threads summed
};

/// Fills curve.mean, stddev, normalized and indices from curve.values ([level][repeat], no NaN).
void summarize_curve(MetricCurve& curve, const std::vector<double>& levels, bool monotone_expected);

struct SweepResult {
  std::string perturbation;
  std::string level_unit;
  std::vector<double> levels;
  int repeats = 0;
  std::uint64_t seed = 0;
  bool monotone_expected = false;
  std::map<std::string, metrics::MetricOptions> metric_options;  ///< resolved, by metric name
  std::vector<MetricCurve> curves;  ///< in the order of SweepOptions::metrics
  double seconds = 0.0;             ///< wall time
  int threads = 1;                  ///< OpenMP threads that ran the jobs (each job single-threaded)
};

/// The Sinkhorn values a sweep can report: "debiased" (the divergence S_eps, 0 at X' = X; the
/// default) and "biased" (<P_eps, C>, the metric's own default value).
const std::vector<std::string>& sinkhorn_variants();

/// Sets options.metric_options["sinkhorn"]["debiased"] for `variant`.
/// @throws std::invalid_argument "--sinkhorn: unknown variant 'x' (debiased, biased)"
void set_sinkhorn_variant(SweepOptions& options, const std::string& variant);

/// "debiased" or "biased" from the resolved Sinkhorn options of a sweep, "" if it has no Sinkhorn curve.
std::string sinkhorn_variant(const SweepResult& result);

struct SweepProgress {
  int done = 0, total = 0;  ///< (level, repeat) jobs
  double elapsed_seconds = 0.0;
};
using ProgressCallback = std::function<void(const SweepProgress&)>;

/// Validates options (validate_sweep_options), then for
/// every (level k, repeat r) job: X' = apply_perturbation(X, l_k, perturbation_seed(seed, r)) and every
/// metric(X', X) — X' is the "prediction", X the target — with metric_seed(seed, r).
/// @param patch  N by 3; @param rings N ring ids (ring_dropout only; may be empty otherwise)
/// @param progress  called after each job, serialised (never concurrently), from a worker thread
/// @throws std::invalid_argument for bad options or inputs
/// @note jobs run in parallel (OpenMP, dynamic schedule); each job and each metric is deterministic and
///   thread-count independent, so the result is the same on any thread count (timings aside).
SweepResult run_sweep(const Cloud& patch, const std::vector<int>& rings, const SweepOptions& options,
                      const ProgressCallback& progress = {});

/// What the JSON records besides the result.
struct SweepContext {
  std::string input;      ///< path or "simulate:..."
  std::string command;    ///< the full command line that reproduces the run
  nlohmann::json patch = nlohmann::json::object();  ///< patch selection details
};

/// {"perturbation", "input", "points", "levels", "metrics": {name: {"mean", "std", "normalized",
///  "values" ([level][repeat]), "seconds"}}, "indices": {name: {...}}, "params": {..., "sinkhorn": "debiased" or
///  "biased" and "sinkhorn_value" (its definition) when a Sinkhorn curve is swept}, "command"}
nlohmann::json sweep_json(const SweepResult& result, Eigen::Index points, const SweepContext& context);

/// The sweep JSONs of the shards of one sweep (run_sweep with shard_index 0 .. shard_count - 1, each
/// given once, in any order) as the unsharded sweep's JSON: each job's values from the shard that ran it,
/// statistics and indices recomputed, "seconds" summed over the shards (their timings are all that differs).
/// Keys other than the sweep's ("provenance", "shard", "kind") are taken from the first shard.
/// @throws std::invalid_argument "pcdist::sensitivity::merge_sweep_shards: ..." when they are not the
///   shards of one sweep (a setting differs, a job is in none or in two)
nlohmann::json merge_sweep_shards(const std::vector<nlohmann::json>& shards);

/// CSV of a sweep JSON, one row per level: level,<m>_mean,<m>_std,<m>_normalized for each metric in the
/// sweep's order ("metric_order"), after one '#'-comment line with its command.
void write_sweep_csv(const nlohmann::json& sweep, std::ostream& out);

}  // namespace pcdist::sensitivity
