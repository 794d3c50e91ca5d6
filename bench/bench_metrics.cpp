// Every metric of metric_specs(), value and gradient (d/dX), through the spec's evaluator, so a new
// metric is benchmarked without touching this file (it gets the default schedule). The schedule says
// how far each family runs on this machine's budget:
//   default (cd, hd, swd, sgw): N = 256 .. 16384, 1 and 2 threads, random and patch inputs;
//   emd, emd_gradient: to 8192, 1 thread (the default auction bids on one thread);
//   emd_exact: to 2048, 1 thread (Jonker-Volgenant, O(N^3)), no gradient family;
//   sinkhorn (default blur 0.1, eps 0.02: on the unit-cube random clouds a blur of about their spacing;
//   the automatic solver, multiscale from 4096 points):
//   random to 8192 with 1 thread and 4096 with 2,
//   patch to 2048; sinkhorn_gradient random to 2048; sinkhorn_debiased_gradient random to 1024, 1 thread.
//   whole scans (input `scan`, N = 8192 .. 131072, 5 repetitions): cd, hd, swd, sgw with 1 and 2 threads,
//   emd (and no gradient) with 1, emd_bidders2 (bidders = 2) with 2; sinkhorn (multiscale from 4096 points) at
//   8192 only, 2 threads, 1 repetition (it stops at max_iterations there: docs/benchmarks.md); not emd_exact (O(N^3)).
//   build/bench/pcdist_bench --benchmark_filter='/scan/' (scripts/bench_scan.sh: times, peak memory, plot)
// Counters: every numeric parameter the metric reports (bids, phases, epsilon, marginal_error, ...;
// "iterations" is renamed <metric>_iterations: that key is Google Benchmark's own in the JSON), value,
// converged (1/0) and, where a gap bound is reported, gap_rel = gap_bound / value.
//   build/bench/pcdist_bench --benchmark_filter='BM_(cd|hd)'

#include <map>

#include "bench_common.hpp"
#include "pcdist/metrics/metric_spec.hpp"

namespace {

using namespace pcdist;
using namespace pcdist::metrics;
using pcdist::bench::Input;

bench::Body timed(const MetricSpec& spec, const MetricOptions& options, bool gradient) {
  return [&spec, options, gradient](benchmark::State& state, const Cloud& x, const Cloud& y) {
    MetricOutput r;
    for (auto _ : state) {
      r = spec.evaluator(x, y, options, {.gradient_x = gradient});
      // the whole result: DoNotOptimize(r.value) (GCC 12, Google Benchmark 1.7's "+m,r" on one double member)
      // left the value counter 0 in every row
      benchmark::DoNotOptimize(r);
    }
    for (const auto& p : r.params) {
      const std::string name = p.name == "iterations" ? spec.name + "_iterations" : p.name;
      if (std::holds_alternative<std::int64_t>(p.value)) state.counters[name] = static_cast<double>(std::get<std::int64_t>(p.value));
      if (std::holds_alternative<double>(p.value)) state.counters[name] = std::get<double>(p.value);
      if (p.name == "gap_bound" && r.value > 0.0) state.counters["gap_rel"] = std::get<double>(p.value) / r.value;
    }
    state.counters["value"] = r.value;
    state.counters["converged"] = r.status == Status::converged ? 1 : 0;
  };
}

/// One family of a metric: a name suffix, options over the metric's defaults, and its reach.
struct Run {
  std::string suffix;  ///< "" or "_gradient", "_debiased_gradient"
  bool gradient = false;
  std::map<std::string, OptionValue> options;
  std::int64_t max_n = 16384;
  std::vector<int> threads = {1, 2};
  std::vector<Input> inputs = {Input::random, Input::patch};
  std::int64_t max_n_2_threads = 0;
  std::int64_t min_n = 256;
  int repetitions = 0;
};

/// The whole-scan families of a metric (input scan, 8192 .. kWholeScan, 5 repetitions: the table takes medians).
std::vector<Run> scan_schedule(const std::string& metric) {
  const std::vector<Input> scan = {Input::scan};
  constexpr int kScanRepetitions = 5;
  if (metric == "cd" || metric == "hd" || metric == "swd" || metric == "sgw")
    return {{"", false, {}, bench::kWholeScan, {1, 2}, scan, 0, 8192, kScanRepetitions}};
  // emd: the sequential auction on one thread, and two asynchronous bidders on two (bidders = 2)
  if (metric == "emd")
    return {{"", false, {}, bench::kWholeScan, {1}, scan, 0, 8192, kScanRepetitions},
            {"_bidders2", false, {{"bidders", std::int64_t{2}}}, bench::kWholeScan, {2}, scan, 0, 8192, kScanRepetitions}};
  // sinkhorn at blur 0.1 m on these subsets of two different streets (points metres apart) runs out of its
  // 10000 iterations already at 8192 points; one call there, to show what it costs
  if (metric == "sinkhorn") return {{"", false, {}, 8192, {2}, scan, 0, 8192, 1}};
  return {};
}

std::vector<Run> schedule(const std::string& metric) {
  const std::vector<Input> random = {Input::random}, patch = {Input::patch};
  if (metric == "emd") return {{"", false, {}, 8192, {1}}, {"_gradient", true, {}, 8192, {1}}};
  if (metric == "emd_exact") return {{"", false, {}, 2048, {1}}};
  if (metric == "sinkhorn")
    return {{"", false, {}, 8192, {1, 2}, random, 4096},
            {"", false, {}, 2048, {1, 2}, patch},
            {"_gradient", true, {}, 2048, {1, 2}, random},
            {"_debiased_gradient", true, {{"debiased", true}}, 1024, {1}, random}};
  return {{"", false}, {"_gradient", true}};
}

const bool registered = [] {
  for (const auto& spec : metric_specs()) {
    auto runs = schedule(spec.name);
    for (const auto& run : scan_schedule(spec.name)) runs.push_back(run);
    for (const auto& run : runs) {
      bench::register_family({spec.name + run.suffix, bench::sizes_up_to(run.max_n, run.min_n), run.threads, run.inputs,
                              timed(spec, spec.resolve(run.options), run.gradient), run.repetitions, run.max_n_2_threads});
    }
  }
  return true;
}();

}  // namespace
