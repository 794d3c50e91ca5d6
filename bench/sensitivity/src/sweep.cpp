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

#include "pcdist/metrics/validation.hpp"
#include "pcdist/perturb/perturbation.hpp"
#include "pcdist/perturb/random.hpp"

namespace pcdist::sensitivity {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

void validate_sweep_options(const SweepOptions& o) {
  const auto& info = perturb::perturbation_info(o.perturbation);  // throws "unknown perturbation ..."
  if (o.levels < 2) throw std::invalid_argument(fmt::format("--levels must be >= 2, got {}", o.levels));
  if (o.repeats < 1) throw std::invalid_argument(fmt::format("--repeats must be >= 1, got {}", o.repeats));
  const double v = o.max_level.value_or(info.default_max);
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(fmt::format("--max must be a finite number > 0, got {}", v));
  const bool ok = info.level_limit_inclusive ? v <= info.level_limit : v < info.level_limit;
  if (!ok) {
    throw std::invalid_argument(fmt::format("--max {} out of range for {} ({}): must be {} {}", v, info.name, info.level,
                                            info.level_limit_inclusive ? "<=" : "<", info.level_limit));
  }
  if (o.metrics.empty()) throw std::invalid_argument("--metrics: empty list");
  const auto& known = metrics::known_metric_names();
  for (const auto& m : o.metrics) {
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      throw std::invalid_argument(fmt::format("--metrics: unknown metric '{}' (known: {})", m, fmt::join(known, ", ")));
    }
  }
  const auto& s = o.metric_settings;
  if (s.projections <= 0) throw std::invalid_argument(fmt::format("--projections must be > 0, got {}", s.projections));
  if (s.p != 1 && s.p != 2) throw std::invalid_argument(fmt::format("--p must be 1 or 2, got {}", s.p));
  if (s.sinkhorn_epsilon && !(*s.sinkhorn_epsilon > 0.0 && std::isfinite(*s.sinkhorn_epsilon))) {
    throw std::invalid_argument(fmt::format("--epsilon must be a finite number > 0, got {}", *s.sinkhorn_epsilon));
  }
  if (!(s.emd_relative_gap > 0.0 && std::isfinite(s.emd_relative_gap))) {
    throw std::invalid_argument(fmt::format("--emd-gap must be a finite number > 0, got {}", s.emd_relative_gap));
  }
}

double effective_max_level(const SweepOptions& o) {
  return o.max_level.value_or(perturb::perturbation_info(o.perturbation).default_max);
}

metrics::MetricSettings sweep_metric_settings() {
  metrics::MetricSettings s;
  s.sinkhorn_relative_epsilon = 1e-2;
  return s;
}

nlohmann::json metric_settings_json(const metrics::MetricSettings& s, const std::vector<std::string>& names) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& name : names) {
    if (name == "cd") out[name] = {{"squared", true}};
    if (name == "hd") out[name] = nlohmann::json::object();
    if (name == "emd") out[name] = {{"algorithm", "auction"}, {"cost", "euclidean"}, {"relative_gap", s.emd_relative_gap}};
    if (name == "emd_exact") out[name] = {{"cost", "euclidean"}};
    if (name == "sinkhorn") {
      out[name] = {{"cost", "squared_euclidean"},
                   {"epsilon", s.sinkhorn_epsilon ? nlohmann::json(*s.sinkhorn_epsilon) : nlohmann::json(nullptr)},
                   {"relative_epsilon", s.sinkhorn_relative_epsilon},
                   {"epsilon_rule", s.sinkhorn_epsilon ? "absolute" : "relative_epsilon * bbox_diagonal^2 per pair"},
                   {"max_iterations", s.sinkhorn_max_iterations},
                   {"tolerance", s.sinkhorn_tolerance},
                   {"value", "<P_eps, C> (biased: > 0 at level 0)"}};
    }
    if (name == "swd") out[name] = {{"projections", s.projections}, {"p", s.p}, {"seed", "metric_seed(seed, repeat)"}};
    if (name == "sgw") out[name] = {{"projections", s.projections}, {"seed", "metric_seed(seed, repeat)"}};
  }
  return out;
}

std::vector<double> sweep_levels(int count, double max_level) {
  if (count < 2) throw std::invalid_argument(fmt::format("--levels must be >= 2, got {}", count));
  if (!(std::isfinite(max_level) && max_level > 0.0)) {
    throw std::invalid_argument(fmt::format("--max must be a finite number > 0, got {}", max_level));
  }
  std::vector<double> levels(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) levels[k] = max_level * double(k) / double(count - 1);
  levels.back() = max_level;
  return levels;
}

std::uint64_t perturbation_seed(std::uint64_t seed, int repeat) { return perturb::mix_seed(seed, 2 * std::uint64_t(repeat)); }
std::uint64_t metric_seed(std::uint64_t seed, int repeat) { return perturb::mix_seed(seed, 2 * std::uint64_t(repeat) + 1); }

SweepResult run_sweep(const Cloud& patch, const std::vector<int>& rings, const SweepOptions& o,
                      const ProgressCallback& progress) {
  validate_sweep_options(o);
  metrics::require_valid_cloud(patch, "pcdist::sensitivity::run_sweep", "patch");
  if (perturb::perturbation_info(o.perturbation).needs_rings && rings.size() != static_cast<std::size_t>(patch.rows())) {
    throw std::invalid_argument(fmt::format("--perturbation {} needs one ring id per point ({} ids for {} points)",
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
  result.metric_settings = o.metric_settings;

  const int k_count = o.levels, r_count = o.repeats;
  const auto m_count = static_cast<int>(o.metrics.size());
  const int jobs = k_count * r_count;
  // values[m][k][r]; seconds[job][m]
  std::vector<std::vector<std::vector<double>>> values(m_count, std::vector<std::vector<double>>(k_count, std::vector<double>(r_count)));
  std::vector<std::vector<double>> seconds(jobs, std::vector<double>(m_count, 0.0));
  std::mutex mutex;
  int done = 0;
  std::exception_ptr error;

#pragma omp parallel
  {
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
      const int k = job / r_count, r = job % r_count;
      const Cloud perturbed = perturb::apply_perturbation(o.perturbation, patch, result.levels[k], perturbation_seed(o.seed, r), rings);
      for (int m = 0; m < m_count; ++m) {
        const auto t0 = Clock::now();
        metrics::MetricSettings settings = o.metric_settings;
        settings.seed = metric_seed(o.seed, r);
        values[m][k][r] = metrics::evaluate_metric(o.metrics[m], perturbed, patch, settings).value;
        seconds[job][m] = seconds_since(t0);
      }
      std::lock_guard lock(mutex);
      ++done;
      if (progress) progress({done, jobs, seconds_since(start)});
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
    for (int k = 0; k < k_count; ++k) {
      const auto& v = values[m][k];
      double mean = 0.0;
      for (const double x : v) mean += x;
      mean /= double(r_count);
      double ss = 0.0;
      for (const double x : v) ss += (x - mean) * (x - mean);
      curve.mean.push_back(mean);
      curve.stddev.push_back(r_count > 1 ? std::sqrt(ss / double(r_count - 1)) : 0.0);
    }
    curve.normalized = normalize_by_max(curve.mean);
    curve.indices = compute_indices(result.levels, curve.mean, curve.stddev, result.monotone_expected);
    for (int job = 0; job < jobs; ++job) curve.seconds += seconds[job][m];
    result.curves.push_back(std::move(curve));
  }
  result.seconds = seconds_since(start);
  return result;
}

}  // namespace pcdist::sensitivity
