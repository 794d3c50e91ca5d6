#include "metric_runner.hpp"

#include <chrono>

#include "pcdist/metrics_json/spec_json.hpp"

namespace pcdist::cli {

MetricReport run_metric(const metrics::MetricSpec& spec, const Cloud& x, const Cloud& y,
                        const metrics::MetricOptions& options) {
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
  report.name = spec.name;
  const auto start = std::chrono::steady_clock::now();
  const metrics::MetricOutput e = spec.evaluate(x, y, options);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.value = e.value;
  report.status = std::string(metrics::to_string(e.status));
  report.params = metrics::params_json(e.params);
  return report;
}

}  // namespace pcdist::cli
