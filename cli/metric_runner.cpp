#include "metric_runner.hpp"

#include <chrono>

namespace pcdist::cli {

MetricReport run_metric(const std::string& name, const Cloud& x, const Cloud& y, const metrics::MetricSettings& settings) {
  // The OpenMP thread pool is started before the clock (a one-off cost of the process, not of the metric).
  static const bool pool_started = [] {
    int threads = 0;
#pragma omp parallel
    {
#pragma omp atomic
      ++threads;
    }
    return threads > 0;
  }();
  (void)pool_started;
  MetricReport report;
  report.name = name;
  const auto start = std::chrono::steady_clock::now();
  metrics::MetricEvaluation e = metrics::evaluate_metric(name, x, y, settings);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.value = e.value;
  report.status = std::string(metrics::to_string(e.status));
  report.params = std::move(e.params);
  return report;
}

}  // namespace pcdist::cli
