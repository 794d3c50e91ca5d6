#include "pcdist/sensitivity/sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pcdist/metrics/validation.hpp"
#include "pcdist/metrics_json/spec_json.hpp"
#include "pcdist/perturb/perturbation.hpp"
#include "pcdist/perturb/random.hpp"

namespace pcdist::sensitivity {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

constexpr const char* kValidate = "pcdist::sensitivity::validate_sweep_options";

void validate_sweep_options(const SweepOptions& o) {
  const auto& info = perturb::perturbation_info(o.perturbation);  // throws "unknown perturbation ..."
  if (o.levels < 2) throw std::invalid_argument(fmt::format("{}: levels must be >= 2, got {}", kValidate, o.levels));
  if (o.repeats < 1) throw std::invalid_argument(fmt::format("{}: repeats must be >= 1, got {}", kValidate, o.repeats));
  const double v = o.max_level.value_or(info.default_max);
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(fmt::format("{}: max_level must be a finite number > 0, got {}", kValidate, v));
  const bool ok = info.level_limit_inclusive ? v <= info.level_limit : v < info.level_limit;
  if (!ok) {
    throw std::invalid_argument(fmt::format("{}: max_level {} out of range for {} ({}): must be {} {}", kValidate, v, info.name, info.level,
                                            info.level_limit_inclusive ? "<=" : "<", info.level_limit));
  }
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count)
    throw std::invalid_argument(fmt::format("{}: shard_index must be in 0 .. shard_count - 1 and shard_count >= 1, got {} of {}",
                                            kValidate, o.shard_index, o.shard_count));
  if (o.metrics.empty()) throw std::invalid_argument(fmt::format("{}: metrics: empty list", kValidate));
  for (const auto& m : o.metrics) {
    if (!metrics::is_metric(m)) {
      throw std::invalid_argument(
          fmt::format("{}: metrics: unknown metric '{}' (known: {})", kValidate, m, fmt::join(metrics::metric_names(), ", ")));
    }
  }
  for (const auto& [name, given] : o.metric_options) {
    if (!metrics::is_metric(name))
      throw std::invalid_argument(fmt::format("{}: metric_options for unknown metric '{}'", kValidate, name));
    (void)metrics::find_metric(name).resolve(given);  // throws naming the metric and option
  }
}

double effective_max_level(const SweepOptions& o) {
  return o.max_level.value_or(perturb::perturbation_info(o.perturbation).default_max);
}

MetricOverrides sweep_metric_overrides() { return {{"sinkhorn", {{"debiased", true}}}}; }

const std::vector<std::string>& sinkhorn_variants() {
  static const std::vector<std::string> names{"debiased", "biased"};
  return names;
}

void set_sinkhorn_variant(SweepOptions& options, const std::string& variant) {
  if (variant != "debiased" && variant != "biased") {
    throw std::invalid_argument(
        fmt::format("pcdist::sensitivity::set_sinkhorn_variant: variant must be one of {}, got '{}'",
                    fmt::join(sinkhorn_variants(), ", "), variant));
  }
  options.metric_options["sinkhorn"]["debiased"] = variant == "debiased";
}

std::string sinkhorn_variant(const SweepResult& result) {
  const auto it = result.metric_options.find("sinkhorn");
  if (it == result.metric_options.end()) return "";
  return it->second.boolean("debiased") ? "debiased" : "biased";
}

nlohmann::json metric_options_json(const std::map<std::string, metrics::MetricOptions>& options) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, resolved] : options) {
    out[name] = metrics::options_json(resolved);
    if (resolved.has("seed")) out[name]["seed"] = "metric_seed(seed, repeat)";
  }
  return out;
}

std::vector<double> sweep_levels(int count, double max_level) {
  if (count < 2) throw std::invalid_argument(fmt::format("pcdist::sensitivity::sweep_levels: count must be >= 2, got {}", count));
  if (!(std::isfinite(max_level) && max_level > 0.0)) {
    throw std::invalid_argument(fmt::format("pcdist::sensitivity::sweep_levels: max_level must be a finite number > 0, got {}", max_level));
  }
  std::vector<double> levels(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) levels[k] = max_level * double(k) / double(count - 1);
  levels.back() = max_level;
  return levels;
}

std::uint64_t perturbation_seed(std::uint64_t seed, int repeat) { return perturb::mix_seed(seed, 2 * std::uint64_t(repeat)); }
std::uint64_t metric_seed(std::uint64_t seed, int repeat) { return perturb::mix_seed(seed, 2 * std::uint64_t(repeat) + 1); }

void summarize_curve(MetricCurve& curve, const std::vector<double>& levels, bool monotone_expected) {
  curve.mean.clear();
  curve.stddev.clear();
  for (const auto& v : curve.values) {
    const auto r_count = static_cast<double>(v.size());
    double mean = 0.0;
    for (const double x : v) mean += x;
    mean /= r_count;
    double ss = 0.0;
    for (const double x : v) ss += (x - mean) * (x - mean);
    curve.mean.push_back(mean);
    curve.stddev.push_back(v.size() > 1 ? std::sqrt(ss / (r_count - 1)) : 0.0);
  }
  curve.normalized = normalize_by_max(curve.mean);
  curve.indices = compute_indices(levels, curve.mean, curve.stddev, monotone_expected);
}

SweepResult run_sweep(const Cloud& patch, const std::vector<int>& rings, const SweepOptions& o,
                      const ProgressCallback& progress) {
  validate_sweep_options(o);
  metrics::require_valid_cloud(patch, "pcdist::sensitivity::run_sweep", "patch");
  if (perturb::perturbation_info(o.perturbation).needs_rings && rings.size() != static_cast<std::size_t>(patch.rows())) {
    throw std::invalid_argument(fmt::format("pcdist::sensitivity::run_sweep: perturbation {} needs one ring id per point ({} ids for {} points)",
                                            o.perturbation, rings.size(), patch.rows()));
  }
  const auto start = Clock::now();
  const auto& info = perturb::perturbation_info(o.perturbation);
  SweepResult result;
  result.perturbation = info.name;
  result.level_unit = info.level;
  result.levels = sweep_levels(o.levels, o.max_level.value_or(info.default_max));
  result.repeats = o.repeats;
  result.seed = o.seed;
  result.monotone_expected = result.levels.back() <= info.monotone_up_to;
  std::vector<const metrics::MetricSpec*> specs;
  for (const auto& name : o.metrics) {
    const auto& spec = metrics::find_metric(name);
    const auto given = o.metric_options.find(name);
    result.metric_options[name] = spec.resolve(given == o.metric_options.end() ? std::map<std::string, metrics::OptionValue>{}
                                                                                : given->second);
    specs.push_back(&spec);
  }

  const int k_count = o.levels, r_count = o.repeats;
  const auto m_count = static_cast<int>(o.metrics.size());
  const int jobs = k_count * r_count;
  // values[m][k][r]; seconds[job][m]
  std::vector<std::vector<std::vector<double>>> values(
      m_count, std::vector<std::vector<double>>(k_count, std::vector<double>(r_count, std::numeric_limits<double>::quiet_NaN())));
  std::vector<std::vector<double>> seconds(jobs, std::vector<double>(m_count, 0.0));
  std::mutex mutex;
  int done = 0;
  std::exception_ptr error;

  int threads = 1;
#pragma omp parallel
  {
#pragma omp single nowait
    threads = omp_get_num_threads();
    // Jobs are the parallel unit; the metrics run single-threaded inside them. Setting this thread's
    // nthreads-var also matters for correctness: metrics::brute_force sizes its per-thread buffers by
    // omp_get_max_threads(), which inside an (inactive) nested region would otherwise over-count.
    omp_set_num_threads(1);
#pragma omp for schedule(dynamic, 1)
  for (int job = 0; job < jobs; ++job) {
    try {
      {
        std::lock_guard lock(mutex);
        if (error) continue;
      }
      if (job % o.shard_count != o.shard_index) continue;  // another shard's job
      const int k = job / r_count, r = job % r_count;
      const Cloud perturbed = perturb::apply_perturbation(o.perturbation, patch, result.levels[k], perturbation_seed(o.seed, r), rings);
      for (int m = 0; m < m_count; ++m) {
        const auto t0 = Clock::now();
        metrics::MetricOptions options = result.metric_options.at(o.metrics[m]);
        if (options.has("seed")) options.set("seed", static_cast<std::int64_t>(metric_seed(o.seed, r))  /* the uint64 bits */);
        values[m][k][r] = specs[m]->evaluate(perturbed, patch, options).value;
        seconds[job][m] = seconds_since(t0);
      }
      std::lock_guard lock(mutex);
      ++done;
      if (progress) progress({done, (jobs - o.shard_index + o.shard_count - 1) / o.shard_count, seconds_since(start)});
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
    }
  }
  }
  if (error) std::rethrow_exception(error);

  for (int m = 0; m < m_count; ++m) {
    MetricCurve curve;
    curve.metric = o.metrics[m];
    curve.values = values[m];
    if (o.shard_count == 1) summarize_curve(curve, result.levels, result.monotone_expected);
    for (int job = 0; job < jobs; ++job) curve.seconds += seconds[job][m];
    result.curves.push_back(std::move(curve));
  }
  result.seconds = seconds_since(start);
  result.threads = threads;
  return result;
}

}  // namespace pcdist::sensitivity
